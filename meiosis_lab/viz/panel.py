"""The pendant's widgets and their layout; ``teach.Teach`` owns what they do.

Built here so ``teach.py`` reads as the pendant's state and rules only. Every widget shows the
pendant's state and reports a person's change; none of them holds state of its own.
"""

from __future__ import annotations

import html
import types

import numpy as np

from ..orientation import DIRECTIONS

__all__ = ["KEYS", "POSE_FIELDS", "PRESETS", "STEPS", "build", "heartbeat_html"]

POSE_FIELDS = ("x (mm)", "y (mm)", "z (mm)", "roll (°)", "pitch (°)", "yaw (°)")
PRESETS = ("point the gripper…",) + tuple(d for d in DIRECTIONS if d != "toward")
STEPS = (0.5, 1.0, 5.0, 10.0, 20.0)  # [mm or deg] jog steps to choose from
KEYS = ("qa", "ws", "ed", "rf", "tg", "yh")  # per jog row: the key for +, then for -
JOINT_STEP = 0.1  # [deg] the joint sliders' step
GRIP_STEP = 0.5  # [mm] the gripper slider's step
POSE_DECIMALS = 2  # the pose boxes show this many decimals


def build(model, q_deg, width_mm, iframe: str, live: bool, page_url: str):
    """Every widget of the pendant, in a namespace; ``.widget`` is the whole panel.

    Args:
        model: the ``ArmModel`` (joint limits, gripper range).
        q_deg: starting joint angles [deg] (6,), inside the limits.
        width_mm: starting finger gap [mm].
        iframe: HTML of the 3-D view.
        live: an arm is attached (show torque, stop).
        page_url: the meshcat page whose silence means the kernel is gone.
    """
    import ipywidgets as w

    lo, hi = np.degrees(model.limits).T
    g0, g1 = sorted(np.asarray(model.gripper_width_range) * 1e3)
    ns = types.SimpleNamespace()
    ns.joints = [
        w.FloatSlider(
            value=float(v),
            min=float(a),
            max=float(b),
            step=JOINT_STEP,
            description=f"q{k + 1} (°)",
            readout_format=".1f",
            continuous_update=True,
        )
        for k, (v, a, b) in enumerate(zip(q_deg, lo, hi))
    ]
    ns.gripper = w.FloatSlider(
        value=float(np.clip(width_mm, g0, g1)),
        min=g0,
        max=g1,
        step=GRIP_STEP,
        description="grip (mm)",
        readout_format=".1f",
    )
    ns.pose = [
        w.FloatText(description=name, step=1.0, layout=w.Layout(width="170px")) for name in POSE_FIELDS
    ]
    ns.preset = w.Dropdown(options=PRESETS, value=PRESETS[0], layout=w.Layout(width="170px"))
    ns.jog_mode = w.ToggleButtons(
        options=("joints", "base", "tool"),
        value="joints",
        tooltips=("jog one joint", "jog the tool along the table's axes", "jog the tool along its own axes"),
        style={"button_width": "60px"},
    )
    ns.jog_step = w.Dropdown(options=STEPS, value=5.0, description="step", layout=w.Layout(width="150px"))
    ns.jog_minus = [w.Button(description="−", layout=w.Layout(width="36px")) for _ in range(6)]
    ns.jog_plus = [w.Button(description="+", layout=w.Layout(width="36px")) for _ in range(6)]
    ns.jog_labels = [w.Label(layout=w.Layout(width="110px")) for _ in range(6)]
    ns.keys = w.Text(
        placeholder="click here, then jog with keys",
        description="keys",
        continuous_update=True,
        layout=w.Layout(width="260px"),
    )
    ns.home = w.Button(description="home", icon="home")
    ns.stop = w.Button(description="stop", icon="stop", button_style="danger")
    ns.torque = w.ToggleButton(value=True, description="torque on", icon="bolt")
    ns.waypoints = w.Select(options=[], rows=6, layout=w.Layout(width="420px"))
    ns.add = w.Button(description="add pose", icon="plus")
    ns.delete = w.Button(description="delete", icon="trash")
    ns.up = w.Button(description="up", icon="arrow-up")
    ns.down = w.Button(description="down", icon="arrow-down")
    ns.file = w.Text(value="waypoints.json", description="file", layout=w.Layout(width="260px"))
    ns.save = w.Button(description="save", icon="save")
    ns.load = w.Button(description="load", icon="folder-open")
    ns.replay = w.Button(description="replay", icon="play", button_style="success")
    ns.record = w.ToggleButton(
        value=False,
        description="teach by hand",
        icon="hand-paper-o",
        tooltip="torque off, move the arm by hand, poses recorded at a fixed rate; press again to stop",
    )
    ns.readout, ns.status = w.HTML(), w.HTML()
    ns.heartbeat = w.HTML(heartbeat_html(page_url))
    rows = [w.HBox([m, label, p]) for m, label, p in zip(ns.jog_minus, ns.jog_labels, ns.jog_plus)]
    jog = w.VBox([w.HTML("<b>jog</b>"), ns.jog_mode, ns.jog_step, *rows, ns.keys])
    pose = w.VBox([w.HTML("<b>pose vector</b>"), *ns.pose, ns.preset])
    live_row = [ns.torque, ns.stop] if live else []
    edit = w.VBox([ns.add, ns.delete, ns.up, ns.down])
    files = w.VBox([ns.file, w.HBox([ns.save, ns.load]), w.HBox([ns.replay] + ([ns.record] if live else []))])
    ns.widget = w.VBox(
        [
            w.HTML(iframe),
            w.HBox([w.VBox(ns.joints + [ns.gripper]), pose, jog]),
            w.HBox([ns.home, *live_row]),
            w.HBox([w.VBox([w.HTML("<b>waypoints</b>"), ns.waypoints]), edit, files]),
            ns.readout,
            ns.status,
            ns.heartbeat,
        ]
    )
    ns.widget.add_class("meiosis-pendant")
    return ns


def heartbeat_html(page_url: str) -> str:
    """HTML that greys out the pendant with a message once its kernel is gone.

    The meshcat server exits when its kernel does (``server.py``); the page polls it every 2 s
    (``fetch``, ``no-cors``: any answer counts) and after a failed poll covers the panel with
    "The kernel has stopped ...". It runs from an image's ``onerror``, the one way an HTML
    widget runs code (widgets do not run ``<script>``)."""
    url = html.escape(page_url, quote=True)
    script = (
        "var me=this,panel=me.closest('.meiosis-pendant');if(!panel)return;"
        "var t=setInterval(function(){fetch('" + url + "',{mode:'no-cors',cache:'no-store'})"
        ".catch(function(){clearInterval(t);panel.style.opacity=0.45;"
        "panel.style.pointerEvents='none';var d=document.createElement('div');"
        "d.className='meiosis-dead';d.textContent='The kernel has stopped: this pendant no longer "
        "moves anything. Run the notebook cells again (Run, Run All Cells) for a new one.';"
        "d.style.cssText='font-weight:bold;color:#b00020;padding:8px;opacity:1';"
        "panel.parentNode.insertBefore(d,panel);});},2000);"
    )
    return (
        f'<img src="data:," alt="" style="display:none" '
        f'onerror="(function(){{{html.escape(script, quote=True)}}}).call(this)">'
    )
