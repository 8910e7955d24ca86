"""The clamp arm as URDF (shipped template ``twin/data/clamp_arm.urdf``) and as a Pinocchio model.

:func:`arm_urdf` fills the template from :class:`~twin.arm.parameters.ArmParameters`
and the arm's mount (R_M, o) on the ring; :func:`arm_model` parses it with
Pinocchio (``pin.buildModelFromXML``, fixed base: the model's world is the
object frame). Inertias are those of solid bars and a plate (for dynamics and
drawings); the statics use only the masses and their centres.

Every link but the root ``object`` carries ``<visual>`` boxes and cylinders (lever, rod,
cylinder body, mount block, wrist hub, holder, pad plate, felt), sized from the parameters
and the drawing constants below; :func:`visual_model` loads them with Pinocchio
(``pin.buildGeomFromUrdfString``), the recorder draws them posed by the arm statics.
"""

from __future__ import annotations

from importlib import resources
from string import Template
from xml.etree import ElementTree
from xml.sax.saxutils import escape

import numpy as np
import pinocchio as pin

from .parameters import ArmParameters

PAD_FRAME = "pad_face"
"""Frame at the centre of the pad's contact face (the contact point)."""

_BAR_SECTION_M = 0.08  # side of the square bars used for the inertias (and the lever drawn) [m]
_PAD_SIDE_M = (0.16, 0.125)  # pad plate, axial x circumferential [m]

# drawing only [m]: they change no number of the statics
MOUNT_BLOCK_M = 0.11  # cube around the swing pivot
HOLDER_SECTION_M = 0.06
WRIST_HUB_M = (0.045, 0.11)  # radius, length (along the adapt axis X0)
PAD_PLATE_M = 0.012  # steel plate behind the felt
CYLINDER_WALL_M = 0.012  # body radius = bore / 2 + wall
CYLINDER_BODY_OF_BORE = (1.6, 0.06)  # body length = 1.6 bore + 0.06 m
ROD_OF_BORE = (0.5, 0.04)  # free rod length = 0.5 bore + 0.04 m (plus 0.02 m inside the body)


def xml_attribute(text: str) -> str:
    """``text`` as the value of a double-quoted XML attribute: ``& < > "`` escaped, and the
    characters XML 1.0 cannot carry at all (controls, lone surrogates) replaced by ``?``."""
    clean = "".join(c if _xml_char(c) else "?" for c in str(text))
    return escape(clean, {'"': "&quot;", "\t": "&#9;", "\n": "&#10;", "\r": "&#13;"})


def _xml_char(c: str) -> bool:
    o = ord(c)
    return o in (0x9, 0xA, 0xD) or 0x20 <= o <= 0xD7FF or 0xE000 <= o <= 0xFFFD or o >= 0x10000


def _num(x: float) -> str:
    return repr(float(x))


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def _inertial(mass: float, com, diag) -> str:
    if mass == 0:
        return ""
    ixx, iyy, izz = (mass * d for d in diag)
    return (
        f'\n    <inertial>\n      <origin xyz="{_vec(com)}" rpy="0 0 0"/>\n'
        f'      <mass value="{_num(mass)}"/>\n'
        f'      <inertia ixx="{_num(ixx)}" ixy="0" ixz="0" iyy="{_num(iyy)}" iyz="0"'
        f' izz="{_num(izz)}"/>\n'
        f"    </inertial>"
    )


def template() -> Template:
    """The shipped URDF template."""
    text = resources.files("twin").joinpath("data/clamp_arm.urdf").read_text(encoding="utf-8")
    return Template(text)


def _visual_sizes(p: ArmParameters) -> dict[str, str]:
    """Placeholders of the visuals, in the mount frame M (z_M into the part) and the link frames."""
    h, L1, L2, t, s = (
        p.pivot_side, p.lever_length_m, p.holder_length_m, p.felt_thickness_m, _BAR_SECTION_M
    )
    a, b = _PAD_SIDE_M
    mid = -h * L1 / 2  # the rod pushes the lever at mid-length
    rod = ROD_OF_BORE[0] * p.bore_m + ROD_OF_BORE[1]
    body = CYLINDER_BODY_OF_BORE[0] * p.bore_m + CYLINDER_BODY_OF_BORE[1]
    return {
        "mount_block_size": _vec([MOUNT_BLOCK_M] * 3),
        "cylinder_body_xyz": _vec((0, mid, -(s / 2 + rod + body / 2))),
        "cylinder_body_radius": _num(p.bore_m / 2 + CYLINDER_WALL_M),
        "cylinder_body_length": _num(body),
        "lever_bar_xyz": _vec((0, mid, 0)),
        "lever_bar_size": _vec((s, L1 + s, s)),
        "rod_xyz": _vec((0, mid, -(s / 2 + (rod + 0.02) / 2))),
        "rod_radius": _num(p.rod_m / 2),
        "rod_length": _num(rod + 0.02),
        "wrist_radius": _num(WRIST_HUB_M[0]),
        "wrist_length": _num(WRIST_HUB_M[1]),
        "holder_bar_xyz": _vec((0, 0, L2 / 2)),
        "holder_bar_size": _vec((HOLDER_SECTION_M, HOLDER_SECTION_M, L2)),
        "pad_plate_xyz": _vec((0, 0, -PAD_PLATE_M / 2)),
        "pad_plate_size": _vec((a, b, PAD_PLATE_M)),
        "felt_xyz": _vec((0, 0, -t / 2)),
        "felt_size": _vec((a, b, t)),
    }


def arm_urdf(
    p: ArmParameters, rotation: np.ndarray, pivot_m: np.ndarray, name: str = "clamp_arm"
) -> str:
    """URDF text of one arm mounted at pivot o with mount rotation R_M (object frame)."""
    h, L1, L2, t, s = (
        p.pivot_side,
        p.lever_length_m,
        p.holder_length_m,
        p.felt_thickness_m,
        _BAR_SECTION_M,
    )
    bar = lambda length: ((length**2 + s**2) / 12, s**2 / 6)
    lever_t, lever_a = bar(L1)
    holder_t, holder_a = bar(L2)
    a, b = _PAD_SIDE_M
    rated = p.rated_force_N or p.efficiency * p.rated_pressure_Pa * np.pi * p.bore_m**2 / 4
    return template().substitute(
        name=xml_attribute(name),
        mount_xyz=_vec(pivot_m),
        mount_rpy=_vec(pin.rpy.matrixToRpy(np.asarray(rotation, dtype=float))),
        swing_axis=_vec((-h, 0, 0)),
        swing_lower=_num(p.swing_limits_rad[0]),
        swing_upper=_num(p.swing_limits_rad[1]),
        swing_effort=_num(rated * p.moment_arm_m),
        lever_inertial=_inertial(p.lever_mass_kg, (0, -h * L1 / 2, 0), (lever_t, lever_a, lever_t)),
        wrist_xyz=_vec((0, -h * L1, 0)),
        adapt_lower=_num(p.adapt_limits_rad[0]),
        adapt_upper=_num(p.adapt_limits_rad[1]),
        adapt_effort=_num(p.adapt_stiffness_Nm_per_rad * max(map(abs, p.adapt_limits_rad))),
        tilt_lower=_num(p.tilt_limits_rad[0]),
        tilt_upper=_num(p.tilt_limits_rad[1]),
        tilt_effort=_num(p.tilt_stiffness_Nm_per_rad * max(map(abs, p.tilt_limits_rad))),
        holder_inertial=_inertial(p.holder_mass_kg, (0, 0, L2 / 2), (holder_t, holder_t, holder_a)),
        holder_length=_num(L2),
        felt_lower=_num(-p.felt_max_compression_m),
        felt_effort=_num(p.felt_stiffness_N_per_m * p.felt_max_compression_m),
        pad_inertial=_inertial(
            p.pad_mass_kg,
            (0, 0, t / 2),
            ((b**2 + t**2) / 12, (a**2 + t**2) / 12, (a**2 + b**2) / 12),
        ),
        felt_thickness=_num(t),
        **_visual_sizes(p),
    )


def arm_model(urdf: str) -> pin.Model:
    """Pinocchio model (fixed base, world = object frame) of an arm URDF; nq = 4."""
    model = pin.buildModelFromXML(urdf)
    names = tuple(model.names)[1:]
    if names != ("swing", "adapt", "tilt", "felt"):
        raise AssertionError(f"unexpected joints {names} in the clamp-arm URDF")
    return model


def visual_model(model: pin.Model, urdf: str) -> pin.GeometryModel:
    """The arm's visual geometry (boxes and cylinders) as Pinocchio loads it from the URDF.

    Pinocchio names the k-th visual of a link ``<link>_<k>``; :func:`visual_names` maps those
    names to the URDF's own visual and material names.
    """
    return pin.buildGeomFromUrdfString(model, urdf, pin.GeometryType.VISUAL)


def visual_names(urdf: str) -> dict[str, tuple[str, str]]:
    """``{"<link>_<k>": (visual name, material name)}`` for every visual of the URDF, in order."""
    out = {}
    for link in ElementTree.fromstring(urdf).iter("link"):
        for k, visual in enumerate(link.iter("visual")):
            material = visual.find("material")
            out[f"{link.get('name')}_{k}"] = (
                visual.get("name") or f"{link.get('name')}_{k}",
                "" if material is None else material.get("name", ""),
            )
    return out
