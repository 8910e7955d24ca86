r"""Plant model: a transport vehicle on a rough road carrying the ring, which rolls the part.

World frame W: x forward, y left, z up; gravity (0, 0, -g). The part's axis X0
lies along the vehicle's x. Prescribed motions (all smooth):

- road heave of the vehicle, z_v(t) = A_h sin(2 pi f_h t), and its pitch about y,
  theta(t) = A_p sin(2 pi f_p t) (one harmonic each: the body modes of a truck);
- braking: forward acceleration -b(t), b = D sin^2(pi (t - t_b) / T_b) on [t_b, t_b + T_b];
- the ring rolls the part about X0 by psi(t) = 2 pi n s((t - t_r) / T_r), with the
  quintic s(u) = 10u^3 - 15u^4 + 6u^5 on [0, 1] (zero rate and acceleration at both ends).

Orientation of the object frame R = R_y(theta) R_x(psi); part centre at
p = (x_v, 0, z_v) + R_y(theta) (0, 0, h), h its height above the pitch axis.
Then, in world axes,

.. math::

    \omega = \dot\theta e_y + \dot\psi\, R_y e_x, \qquad
    \alpha = \ddot\theta e_y + \ddot\psi\, R_y e_x + \dot\psi \dot\theta\, e_y \times R_y e_x,

and :math:`\ddot p`; the outputs are these in object-frame axes (R^T v), with the
gravity direction R^T (0, 0, -1): what the optimizer FMU takes as inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from ..units import STANDARD_GRAVITY_MPS2
from .variables import AXES, POSITIVE, Variable


@dataclass(frozen=True)
class TransportRoll:
    """Parameters of the plant (FMU parameter name, unit, description per field)."""

    heave_amplitude: float = 0.01
    heave_frequency: float = 1.5
    pitch_amplitude: float = 0.01
    pitch_frequency: float = 1.1
    part_height: float = 1.5
    brake_deceleration: float = 2.0
    brake_start: float = 7.5
    brake_duration: float = 2.0
    roll_start: float = 1.0
    roll_duration: float = 6.0
    roll_turns: float = 1.0
    gravity: float = STANDARD_GRAVITY_MPS2

    def roll(self, t):
        """psi and its first two derivatives, each (T,) [rad, rad/s, rad/s^2]."""
        u = np.clip((np.asarray(t, dtype=float) - self.roll_start) / self.roll_duration, 0.0, 1.0)
        inside = (u > 0.0) & (u < 1.0)
        total = 2.0 * math.pi * self.roll_turns
        s = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        ds = 30.0 * u**2 * (1.0 - u) ** 2 / self.roll_duration
        dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / self.roll_duration**2
        return total * s, total * ds * inside, total * dds * inside

    def pitch(self, t):
        """theta and its first two derivatives, (T,) each [rad, rad/s, rad/s^2]."""
        w = 2.0 * math.pi * self.pitch_frequency
        t = np.asarray(t, dtype=float)
        a = self.pitch_amplitude
        return a * np.sin(w * t), a * w * np.cos(w * t), -a * w * w * np.sin(w * t)

    def heave(self, t):
        """z_v and its second derivative, (T,) each [m, m/s^2]."""
        w = 2.0 * math.pi * self.heave_frequency
        t = np.asarray(t, dtype=float)
        return self.heave_amplitude * np.sin(w * t), -self.heave_amplitude * w * w * np.sin(w * t)

    def braking(self, t):
        """Forward acceleration of the vehicle, (T,) [m/s^2] (negative while braking)."""
        u = (np.asarray(t, dtype=float) - self.brake_start) / self.brake_duration
        inside = (u > 0.0) & (u < 1.0)
        return -self.brake_deceleration * np.sin(math.pi * u) ** 2 * inside

    def orientation(self, t) -> np.ndarray:
        """R = R_y(theta) R_x(psi), object frame to world, (T, 3, 3)."""
        return _rot_y(self.pitch(t)[0]) @ _rot_x(self.roll(t)[0])

    def kinematics(self, t) -> dict[str, np.ndarray]:
        """Plant outputs at times t (T,): object-frame vectors (T, 3) and angles (T,)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        theta, dtheta, ddtheta = self.pitch(t)
        psi, dpsi, ddpsi = self.roll(t)
        z, ddz = self.heave(t)
        Ry = _rot_y(theta)
        R = Ry @ _rot_x(psi)
        e_y = np.array([0.0, 1.0, 0.0])
        axis = Ry[:, :, 0]  # R_y e_x, world
        omega = dtheta[:, None] * e_y + dpsi[:, None] * axis
        alpha = (ddtheta[:, None] * e_y + ddpsi[:, None] * axis
                 + (dpsi * dtheta)[:, None] * np.cross(e_y, axis))
        h = self.part_height
        lever_d = np.stack([np.cos(theta), 0 * theta, -np.sin(theta)], axis=1)
        lever = np.stack([np.sin(theta), 0 * theta, np.cos(theta)], axis=1)
        accel = (np.stack([self.braking(t), 0 * t, ddz], axis=1)
                 + h * (ddtheta[:, None] * lever_d - (dtheta**2)[:, None] * lever))
        to_object = np.swapaxes(R, 1, 2)
        def local(v):
            return np.einsum("tij,tj->ti", to_object, v)
        return {
            "gravity_dir": local(np.broadcast_to([0.0, 0.0, -1.0], (len(t), 3))),
            "accel": local(accel),
            "alpha": local(alpha),
            "omega": local(omega),
            "roll_angle": psi,
            "pitch_angle": theta,
            "heave": z,
        }


def _rot_x(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    rows = [np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)]
    return np.stack(rows, -2)


def _rot_y(a):
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    rows = [np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)]
    return np.stack(rows, -2)


_PARAMETERS = {
    "heave_amplitude": ("m", "Amplitude A_h of the road heave of the vehicle"),
    "heave_frequency": ("Hz", "Frequency f_h of the road heave"),
    "pitch_amplitude": ("rad", "Amplitude A_p of the vehicle's pitch about its y axis"),
    "pitch_frequency": ("Hz", "Frequency f_p of the pitch"),
    "part_height": ("m", "Height h of the part centre above the pitch axis"),
    "brake_deceleration": ("m/s2", "Peak deceleration D of the braking (sin^2 pulse)"),
    "brake_start": ("s", "Start t_b of the braking"),
    "brake_duration": ("s", "Duration T_b of the braking (> 0)"),
    "roll_start": ("s", "Start t_r of the ring's roll"),
    "roll_duration": ("s", "Duration T_r of the roll (> 0)"),
    "roll_turns": (None, "Turns n of the roll about the part axis X0 (1 = 360 deg)"),
    "gravity": ("m/s2", "Magnitude of gravity (informative; the outputs give its direction)"),
}

_OUTPUTS = (
    ("gravity_dir", None, "Direction of gravity, {a} (object frame, unit vector)"),
    ("accel", "m/s2",
     "Acceleration of the part centre, {a} (object-frame axes, gravity not included)"),
    ("alpha", "rad/s2", "Angular acceleration of the part, {a} (object-frame axes)"),
    ("omega", "rad/s", "Angular velocity of the part, {a} (object-frame axes)"),
)
SCALAR_OUTPUTS = (
    ("roll_angle", "rad", "Roll angle psi of the ring about X0"),
    ("pitch_angle", "rad", "Pitch angle theta of the vehicle"),
    ("heave", "m", "Heave z_v of the vehicle"),
)


def plant_variables(plant: TransportRoll | None = None) -> tuple[Variable, ...]:
    """Variables of the plant FMU: its parameters (start = ``plant``), then its outputs.

    Every output is a closed form of time and of every parameter but ``gravity``
    (informative): those are its ``depends_on`` (FMI 2.0 has no time variable, so there it
    depends on no input). ``brake_duration`` and ``roll_duration`` must be > 0.
    """
    plant = plant or TransportRoll()
    positive = {"brake_duration", "roll_duration"}
    variables = [
        Variable(f.name, "Real", "parameter", _PARAMETERS[f.name][1], _PARAMETERS[f.name][0],
                 float(getattr(plant, f.name)), POSITIVE if f.name in positive else None)
        for f in fields(plant)
    ]
    sources = ("time", *(f.name for f in fields(plant) if f.name != "gravity"))
    for name, unit, text in _OUTPUTS:
        variables += [Variable(f"{name}_{a}", "Real", "output", text.format(a=a), unit,
                               depends_on=sources) for a in AXES]
    variables += [Variable(n, "Real", "output", d, u, depends_on=sources)
                  for n, u, d in SCALAR_OUTPUTS]
    return tuple(variables)
