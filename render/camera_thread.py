"""Head cameras rendered on a worker thread, so rendering overlaps the physics.

    cameras = CameraThread(model, names)       # the GL context lives on the thread
    cameras.submit(data.qpos)                   # a frame is due: snapshot the pose, return at once
    ...                                         # main thread: physics, brains (MuJoCo releases the GIL)
    images = cameras.collect()                  # {camera name: (160, 208, 3) uint8}, waits if needed

The thread renders from its own `MjData`, rebuilt from the submitted `qpos`
with `mj_kinematics` and `mj_camlight`, so what it draws is exactly the
submitted instant, whatever the main thread does meanwhile. One frame is in
flight at a time; `collect` hands back the images of the last `submit`. The
result does not depend on thread timing: same submissions, same images.

On a 2-core machine this hides most of the physics and brain time behind
llvmpipe's rasterising (measured with `switchsim bench speed`).
"""

from __future__ import annotations

import atexit
import threading
import weakref

import mujoco
import numpy as np

from models.ers7 import constants as ers7
from render.head_cameras import HeadCameras


class CameraThread:
    """`HeadCameras.render_all` on a background thread.

    Args:
      model: the compiled model (read-only on the thread; its `vis` quality is
        set by `HeadCameras`, as for synchronous rendering).
      camera_names: the cameras to render, in order.
      width, height: image size in pixels.

    Raises:
      HeadCameraError: no OpenGL context could be made (raised here, in the caller's thread).
    """

    def __init__(self, model: mujoco.MjModel, camera_names, width: int = ers7.CAMERA_WIDTH,
                 height: int = ers7.CAMERA_HEIGHT):
        self.model = model
        self.camera_names = tuple(camera_names)
        self._size = (width, height)
        self._snapshot = mujoco.MjData(model)
        self._job = threading.Event()
        self._done = threading.Event()
        self._ready = threading.Event()
        self._stopping = threading.Event()
        self._pending = False
        self._images: dict[str, np.ndarray] | None = None
        self._error: BaseException | None = None
        self.render_seconds = 0.0  # Wall time the thread spent rendering (overlapped with the caller).
        self._thread = threading.Thread(target=self._run, name="head-cameras", daemon=True)
        self._thread.start()
        # Stop the thread (and free its GL context on the thread that owns it) when this object
        # goes away or, at the latest, when the interpreter exits: a GL context torn down by the
        # interpreter's shutdown while its thread sleeps crashes the process.
        self._finalizer = weakref.finalize(self, _shutdown, self._job, self._stopping, self._thread)
        # Registered after `mujoco.egl` registered its own exit hook, so it runs first (LIFO),
        # while the EGL display is still there.
        atexit.register(self._finalizer)
        self._ready.wait()
        if self._error is not None:
            error, self._error = self._error, None
            self._thread.join()
            raise error

    @property
    def pending(self) -> bool:
        """A submitted frame has not been collected yet."""
        return self._pending

    def submit(self, qpos: np.ndarray) -> None:
        """Start rendering every camera for the pose `qpos`; returns at once."""
        if self._pending:
            raise RuntimeError("CameraThread.submit: collect() the previous frame first")
        if self._stopping.is_set():
            raise RuntimeError("CameraThread is closed")
        np.copyto(self._snapshot.qpos, qpos)
        self._pending = True
        self._done.clear()
        self._job.set()

    def collect(self) -> dict[str, np.ndarray]:
        """The images of the last submitted pose, {name: (height, width, 3) uint8}; waits for them."""
        if not self._pending:
            raise RuntimeError("CameraThread.collect: nothing was submitted")
        self._done.wait()
        self._pending = False
        if self._error is not None:
            error, self._error = self._error, None
            raise error
        images, self._images = self._images, None
        return images

    def _run(self) -> None:
        try:
            cameras = HeadCameras(self.model, list(self.camera_names), *self._size)
        except BaseException as e:  # Reported to the constructor's caller.
            self._error = e
            self._ready.set()
            return
        self._ready.set()
        from time import perf_counter

        try:
            while True:
                self._job.wait()
                self._job.clear()
                if self._stopping.is_set():
                    break
                try:
                    t0 = perf_counter()
                    mujoco.mj_kinematics(self.model, self._snapshot)
                    mujoco.mj_camlight(self.model, self._snapshot)
                    self._images = cameras.render_all(self._snapshot)
                    self.render_seconds += perf_counter() - t0
                except BaseException as e:  # Re-raised by collect() in the caller's thread.
                    self._error = e
                self._done.set()
        finally:
            try:
                cameras.close()
            except Exception:  # At interpreter exit the EGL display may already be gone.
                pass

    def close(self) -> None:
        """Stop the thread and free its GL context (idempotent)."""
        self._finalizer()
        atexit.unregister(self._finalizer)

    def __enter__(self) -> "CameraThread":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _shutdown(job: threading.Event, stopping: threading.Event, thread: threading.Thread) -> None:
    """Ask the camera thread to finish and wait for it (it closes its cameras itself)."""
    stopping.set()
    job.set()
    if thread.is_alive() and thread is not threading.current_thread():
        thread.join()
