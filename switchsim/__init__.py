"""switchsim: the application — configuration, match loop and referee, scenarios, experiments, command line."""
