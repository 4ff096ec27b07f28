import sys

from switchsim.cli import main

sys.exit(main())
