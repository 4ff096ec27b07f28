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

import threading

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
        self._stop = False
        self._pending = False
        self._images: dict[str, np.ndarray] | None = None
        self._error: BaseException | None = None
        self.render_seconds = 0.0  # Wall time the thread spent rendering (overlapped with the caller).
        self._thread = threading.Thread(target=self._run, name="head-cameras", daemon=True)
        self._thread.start()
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
        if self._stop:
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
                if self._stop:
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
            cameras.close()

    def close(self) -> None:
        """Stop the thread and free its GL context (idempotent)."""
        if self._stop:
            return
        self._stop = True
        self._job.set()
        self._thread.join()

    def __enter__(self) -> "CameraThread":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
