"""``Viewer``: the arm in meshcat, drawn from the MuJoCo model's own geoms.

The geoms are sent once, each under its body's path in the body frame; a pose update is then
one ``set_transform`` per moving body, the body's world pose from MuJoCo's own kinematics
(``mj_kinematics`` with the joint angles and finger slides in ``qpos``), so every body, the
fingers included, sits exactly where the simulation puts it (``bodies``). Frames, the tool
path, targets, point clouds and ink are extra objects; trajectories play as meshcat animations
in the browser and export with the scene to one self-contained HTML file that works offline.
"""

from __future__ import annotations

import html
import os
import pathlib
from collections.abc import Callable, Collection
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..checks import as_flag, as_number, as_path, as_text
from ..deprecated import metres_from_mm
from ..errors import InputError
from ..joint_limits import check_within
from ..kinematics import check_q, fk
from ..model import default_model
from . import camera, inputs
from .batch import batched
from .bodies import place_marker, send_bodies, sort_bodies, transform, world_transforms
from .geometry import VISIBLE_GROUPS, body_shapes, floor_grid, points_material
from .ghost import GHOST, draw_ghost, ghost_path
from .ink_view import InkDrawing, _points
from .server import MeshcatServer, ServerError, visualizer
from .tool_frame import PATH as TOOL_FRAME
from .tool_frame import draw_tool_frame, tool_transform

if TYPE_CHECKING:
    from ..model import ArmModel

__all__ = ["Viewer"]

CLOUD_OPACITY = 0.35  # a point cloud is this solid (0 invisible, 1 solid): the arm shows through


class Viewer(InkDrawing):
    """The meshcat viewer of the arm.

    Args:
        model: an ``ArmModel`` (default: the kit's); a scene model draws its table and paper too.
        zmq_url: connect to a running meshcat server instead of starting one (bound to
            127.0.0.1, stopped with this viewer or its process).
        groups: MuJoCo geom groups to draw (default the visual groups 0, 1, 2).

    A scene's marker (a free body named ``marker``) is drawn held in the gripper, as the arm
    model's ``marker_tip`` site assumes, and moves with it; ``marker_held = False`` draws it
    where the model puts it (in its stand).

    Example:
        >>> viewer = Viewer()          # then display ``viewer`` in a notebook cell
        >>> viewer.set_q(np.radians([30, 60, -100, 0, -50, 0]))
    """

    def __init__(
        self,
        model: ArmModel | None = None,
        *,
        zmq_url: str | None = None,
        groups: Collection[int] = VISIBLE_GROUPS,
    ):
        import mujoco

        groups = inputs.viewer_args(model, zmq_url, groups)
        self.model = model if model is not None else default_model()
        self._server: MeshcatServer | None = None
        if zmq_url is None:
            self._server = MeshcatServer()
            zmq_url = self._server.zmq_url
        self.vis = visualizer(zmq_url)
        mj = self.model.mj_model
        self._data = mujoco.MjData(mj)
        self._fingers = [mj.jnt_qposadr[mj.joint(f).id] for f in ("finger_left", "finger_right")]
        self._shapes = body_shapes(mj, groups)
        self._paths, self._moving, self._marker, self._arm = sort_bodies(mj, self._shapes)
        self.marker_held = self._marker is not None
        self._ink = 0
        home_finger = mj.key_qpos[mj.key("home").id][self._fingers[0]]
        self.q, self.width = self.model.home.copy(), float(self.model.finger_to_width(home_finger))
        self.listeners: list[Callable[[Viewer], Any]] = []  # run after the arm is posed or animated
        self._ghost = False  # the ghost's geoms are sent on first use
        self._draw()
        self.set_camera()
        self.set_q(self.q, self.width)

    # -- the arm ----------------------------------------------------------------------------
    def _node(self, path: str) -> Any:
        """The meshcat node at ``path``, or a clear error once the server is gone."""
        if self._server is not None and not self._server.running:
            raise ServerError(
                "this viewer is closed (its meshcat server has stopped); make a new one with Viewer()."
            )
        return self.vis[path]

    def _draw(self) -> None:
        """Send every geom once, and place the bodies that never move (the scene's sheet...)."""
        import mujoco

        mj, data = self.model.mj_model, self._data
        mujoco.mj_kinematics(mj, data)
        send_bodies(self._node, mj, data, self._shapes, self._paths, self._moving)
        draw_tool_frame(self._node(TOOL_FRAME))
        self._node("/Grid").set_property("visible", False)  # meshcat's grid is not on z = 0
        if 0 not in self._shapes:  # no floor or table in the model: draw a floor grid
            self._node("floor").set_object(floor_grid())

    def body_transforms(
        self, q: ArrayLike, width: float | None = None, *, width_mm: float | None = None
    ) -> dict[str, np.ndarray]:
        """World transforms (4x4) of the moving bodies at ``q`` [rad] (6,) and finger gap
        ``width_mm`` [mm] (None: unchanged), from MuJoCo's kinematics: ``{meshcat path: T}``.
        (``width`` [m] is the old spelling.)"""
        import mujoco

        width = metres_from_mm(width, width_mm, "Viewer.body_transforms(width")
        q = self._check(q)
        mj, data = self.model.mj_model, self._data
        data.qpos[self.model.qpos_ids] = q
        if width is not None:
            data.qpos[self._fingers] = self._finger(width)
        mujoco.mj_kinematics(mj, data)
        if self._marker is not None:  # held: on the tool, as ink.hold_marker puts it; else qpos0
            place_marker(mj, data, self._marker, self.marker_held)
            mujoco.mj_kinematics(mj, data)
        return world_transforms(data, self._moving, self._paths)

    def set_q(self, q: ArrayLike, width: float | None = None, *, width_mm: float | None = None) -> None:
        """Pose the arm: joint angles ``q`` [rad] (6,), finger gap ``width_mm`` [mm], as
        ``Arm.grip`` takes it (None: keep), in one request to meshcat (``batch``). (``width``
        [m] is the old spelling.)"""
        width = metres_from_mm(width, width_mm, "Viewer.set_q(width")
        transforms = self.body_transforms(q, width)
        tool = tool_transform(*fk(q, model=self.model))
        with batched(self):
            for path, T in transforms.items():
                self._node(path).set_transform(T)
            self._node(TOOL_FRAME).set_transform(tool)
        self.q = np.array(q, dtype=float)
        if width is not None:
            self.width = float(width)
        self._notify()

    def set_ghost(self, q: ArrayLike | None = None) -> None:
        """Draw the goal ``q`` [rad] (6,) as a translucent ghost of the arm; None hides it."""
        if q is None:
            if self._ghost:
                self._node(GHOST).set_property("visible", False)
            return
        if not self._ghost:
            draw_ghost(self.vis, self._shapes, self._paths, self._moving)
            self._ghost = True
        transforms = self.body_transforms(q)
        self.body_transforms(self.q, self.width)  # MuJoCo's data back at the arm's own pose
        with batched(self):
            for path, T in transforms.items():
                self._node(ghost_path(path)).set_transform(T)
            self._node(GHOST).set_property("visible", True)

    def _notify(self) -> None:
        for listener in list(self.listeners):
            listener(self)

    def _check(self, q: ArrayLike) -> np.ndarray:
        """``q`` [rad] (6,) inside the joint limits (``joint_limits.check_within``)."""
        q = check_q(q)
        if q.shape != (6,):
            raise InputError(f"q must have shape (6,) in radians, got {q.shape}.")
        return check_within(q, self.model.limits)

    def _finger(self, width: float) -> float:
        """The finger slide [m] for the gap ``width`` [m], inside the gripper's range."""
        w0, w1 = self.model.gripper_width_range
        width = as_number("width", width, "the finger gap [m]")
        if not (min(w0, w1) - 1e-12 <= width <= max(w0, w1) + 1e-12):
            raise InputError(
                f"gripper width {width * 1e3:.1f} mm is outside "
                f"[{w0 * 1e3:.1f}, {w1 * 1e3:.1f}] mm; give a width inside it."
            )
        return float(self.model.width_to_finger(width))

    # -- extras -----------------------------------------------------------------------------
    def frame(self, name: str, p=None, R=None, scale: float = 0.05) -> None:
        """A coordinate frame (x red, y green, z blue, ``scale`` [m] long) at ``p`` [m] with
        rotation ``R`` (3, 3), base frame."""
        import meshcat.geometry as mg

        name, p, R = inputs.name(name), inputs.position(p), inputs.rotation(R)
        scale = inputs.length("scale", scale, 10.0)
        node = self._node(f"frames/{name}")
        node.set_object(mg.triad(scale))
        node.set_transform(transform(p, R))

    def target(self, name: str, p, R=None, radius: float = 0.008, color: int = 0x20A040) -> None:
        """A target: a sphere of ``radius`` [m] at ``p`` [m], with a frame if ``R`` is given."""
        import meshcat.geometry as mg

        name, p, R = inputs.name(name), inputs.position(p, allow_none=False), inputs.rotation(R)
        radius, color = inputs.length("radius", radius, 10.0), inputs.color("color", color)
        node = self._node(f"targets/{name}")
        node["ball"].set_object(mg.Sphere(radius), mg.MeshPhongMaterial(color=color, opacity=0.7))
        if R is not None:
            node["frame"].set_object(mg.triad(4 * radius))
        node.set_transform(transform(p, R))

    def tool_path(self, points: ArrayLike, name: str = "tool", color: int = 0xD04010) -> None:
        """A polyline through ``points`` (n, 3) [m], e.g. ``fk(q_trajectory)[0]``."""
        import meshcat.geometry as mg

        name, color = inputs.name(name), inputs.color("color", color)
        xyz = _points(points, "a tool path")
        self._node(f"paths/{name}").set_object(
            mg.Line(mg.PointsGeometry(xyz.T.astype(np.float32)), mg.LineBasicMaterial(color=color))
        )

    def points(
        self,
        name: str,
        xyz: ArrayLike,
        color: ArrayLike | None = None,
        size: float = 0.005,
        opacity: float = CLOUD_OPACITY,
        fit: bool = True,
    ) -> None:
        """A point cloud (n, 3) [m], e.g. a workspace sample; ``color`` (n, 3) in 0..1 or one
        RGB triple; ``size`` [m]; ``opacity`` in (0, 1] (translucent by default, so the arm
        shows through); ``fit``: move the camera so the cloud and the arm fill the view."""
        import meshcat.geometry as mg

        name, size = inputs.name(name), inputs.length("size", size, 1.0)
        xyz = _points(xyz, "a point cloud")
        opacity = as_number("opacity", opacity, "an opacity in (0, 1]", 0.0, 1.0, above=True)
        fit = as_flag("fit", fit)
        rgb = inputs.rgb((0.2, 0.4, 0.9) if color is None else color, len(xyz))
        self._node(f"clouds/{name}").set_object(
            mg.Points(
                mg.PointsGeometry(xyz.T.astype(np.float32), rgb.T.astype(np.float32)),
                points_material(size, opacity),
            )
        )
        if fit:
            self.set_camera(*camera.fit(np.vstack([self.arm_points(), xyz])))

    def delete(self, what: str) -> None:
        """Remove ``"frames"``, ``"targets"``, ``"paths"``, ``"clouds"``, ``"ink"`` or one of
        their children (``"targets/goal"``)."""
        what = as_text("what", what, "frames, targets, paths, clouds, ink or a child of one")
        if what.split("/")[0] not in ("frames", "targets", "paths", "clouds", "ink"):
            raise InputError(f"cannot delete '{what}': give frames, targets, paths, clouds or ink.")
        self._node(what).delete()

    # -- animation and export ---------------------------------------------------------------
    def animate(
        self,
        q: ArrayLike,
        times: ArrayLike | None = None,
        widths: ArrayLike | None = None,
        fps: float = 30.0,
        repetitions: int = 1,
        play: bool = True,
        ink: ArrayLike | None = None,
        ink_times: ArrayLike | None = None,
        *,
        widths_mm: ArrayLike | None = None,
    ) -> Any:
        """Play a recorded trajectory in the browser with meshcat's animation API.

        Args:
            q: joint angles [rad], shape (n, 6).
            times: sample times [s], shape (n,), increasing (default ``k / fps``).
            widths_mm: finger gaps [mm], shape (n,) (default: the present width); ``widths``
                [m] is the old spelling.
            fps: the animation's frame rate [1/s]; samples land on the nearest frame.
            repetitions: how many times it plays.
            ink: ink points [m], shape (m, 3), each shown from the moment ``ink_times`` [s]
                (m,) it is laid (same clock as ``times``): the ink appears as the nib lays it.

        Returns:
            the ``meshcat.animation.Animation`` sent (also kept in the exported HTML).
        """
        from meshcat.animation import Animation

        q = check_q(q)
        if q.ndim != 2:
            raise InputError(f"a trajectory has shape (n, 6) in radians, got {q.shape}.")
        times, widths, fps, repetitions, play = inputs.animation(
            len(q), times, widths, fps, repetitions, play
        )
        times = np.arange(len(q)) / fps if times is None else np.asarray(times, dtype=float)
        if times.shape != (len(q),) or np.any(np.diff(times) <= 0):
            raise InputError(f"times must be increasing with shape ({len(q)},) in seconds.")
        widths = metres_from_mm(widths, widths_mm, "Viewer.animate(widths")
        widths = np.full(len(q), self.width) if widths is None else np.asarray(widths, float)
        anim = Animation(default_framerate=fps)
        for t, qk, wk in zip(times, q, widths):
            with anim.at_frame(self.vis, int(round(t * fps))) as frame:
                for path, T in self.body_transforms(qk, wk).items():
                    frame[path].set_transform(T)
                frame[TOOL_FRAME].set_transform(tool_transform(*fk(qk, model=self.model)))
        if ink is not None:
            self._animate_ink(anim, ink, ink_times, fps, end=int(round(times[-1] * fps)))
        self._node("").set_animation(anim, play=play, repetitions=repetitions)
        self.q, self.width = q[-1].copy(), float(widths[-1])
        self._notify()
        return anim

    def static_html(self) -> str:
        """The scene (and its animation) as one self-contained HTML page, three.js inlined."""
        return self._node("").static_html()

    def export_html(self, path: str | os.PathLike) -> pathlib.Path:
        """Write ``static_html()`` to ``path``: it opens offline and on JupyterHub."""
        path = as_path("path", path)
        path.write_text(self.static_html(), encoding="utf-8")
        return path

    # -- camera and display -----------------------------------------------------------------
    def set_camera(self, position: ArrayLike | None = None, look_at: ArrayLike | None = None) -> None:
        """Put the camera at ``position`` [m] (base frame, z up), looking at and orbiting about
        ``look_at`` [m]; by default where the arm, as it stands now, fills the view
        (``camera.fit``)."""
        position = None if position is None else inputs.position(position, False, "position")
        look_at = None if look_at is None else inputs.position(look_at, False, "look_at")
        if position is None or look_at is None:
            fitted = camera.fit(self.arm_points())
            position = fitted[0] if position is None else position
            look_at = fitted[1] if look_at is None else look_at
        camera.place(self._node, position, look_at)

    def arm_points(self) -> np.ndarray:
        """Corners (k, 3) [m] of the boxes around the arm's geoms (and a held marker's) at its
        present pose: what the camera frames."""
        bodies = self._arm | ({self._marker} if self.marker_held else set())
        self.body_transforms(self.q, self.width)
        return camera.arm_points(self.model.mj_model, self._data, bodies)

    @property
    def url(self) -> str:
        """The page to open: on JupyterHub through jupyter-server-proxy, else 127.0.0.1."""
        page = self._server.page_url if self._server else self.vis.url().replace("static/", "viewer")
        prefix = os.environ.get("JUPYTERHUB_SERVICE_PREFIX")
        if prefix:
            port = page.split(":")[2].split("/")[0]
            return f"{prefix.rstrip('/')}/proxy/{port}/viewer"
        return page

    def _repr_html_(self) -> str:
        return self.iframe()

    def iframe(self, height: int = 420, static: bool | None = None) -> str:
        """HTML of an iframe showing the live viewer, or (``static``) the scene embedded.
        Default: live, except on JupyterHub without jupyter-server-proxy."""
        height = inputs.height(height)
        static = None if static is None else as_flag("static", static)
        if static is None:
            static = bool(os.environ.get("JUPYTERHUB_SERVICE_PREFIX")) and not _has_proxy()
        if static:
            src = f'srcdoc="{html.escape(self.static_html(), quote=True)}"'
        else:
            src = f'src="{self.url}"'
        return (
            f'<div style="height: {height}px; width: 100%; resize: both; overflow: hidden">'
            f'<iframe {src} style="width: 100%; height: 100%; border: none"></iframe></div>'
        )

    def show(self, height: int = 420, static: bool | None = None) -> None:
        """Display the viewer in a notebook cell (see ``iframe`` for ``static``)."""
        from IPython.display import HTML, display

        height = inputs.height(height)
        display(HTML(self.iframe(height, static)))

    def close(self) -> None:
        """Stop the meshcat server this viewer started (idempotent)."""
        if self._server is not None:
            self._server.stop()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"<meiosis_lab Viewer {self.url}>"


def _has_proxy() -> bool:
    import importlib.util

    return importlib.util.find_spec("jupyter_server_proxy") is not None
