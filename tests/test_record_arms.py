"""The clamp arms as bodies: the URDF's visuals, loaded by Pinocchio and by rerun's URDF
loader, and the logged bodies against Pinocchio's own placements."""

from xml.etree import ElementTree

import numpy as np
import pinocchio as pin
import pytest
import rerun as rr

from twin.arm import FixtureArms
from twin.arm.urdf import visual_model
from twin.frames import roll_gravity
from twin.pipeline import rolling_loads, run, run_many
from twin.record import record_sequence, record_solve
from twin.record.colors import OVER_SUPPLY_RGB, pressure_rgb
from twin.record.reader import mat3x3, read_rrd, series

ANGLES = np.arange(0.0, 91.0, 30.0)
LINKS = ("ring_mount", "lever", "wrist", "holder", "pad", "pad_face")


def _links(urdf: str) -> dict[str, list]:
    """{link: [its <visual> elements]} parsed from the URDF text."""
    return {link.get("name"): link.findall("visual") for link in ElementTree.fromstring(urdf)
            .iter("link")}


def _rgb(packed) -> list[int]:
    return list(int(packed).to_bytes(4, "big")[:3])


def _reference(arms, statics) -> dict[str, dict[str, np.ndarray]]:
    """Per clamp, each visual's object-frame placement from Pinocchio on fresh model data."""
    out = {}
    for i, name in enumerate(arms.names):
        model, urdf = arms.models[i], arms.urdfs[i]
        geometry = visual_model(model, urdf)
        data, gdata = model.createData(), geometry.createData()
        pin.framesForwardKinematics(model, data, np.asarray(statics.q[i], dtype=float))
        pin.updateGeometryPlacements(model, data, geometry, gdata)
        names = [v.get("name") for link in ElementTree.fromstring(urdf).iter("link")
                 for v in link.findall("visual")]
        out[name] = dict(zip(names, (m.homogeneous for m in gdata.oMg)))
    return out


@pytest.fixture(scope="module")
def armed(paper, tmp_path_factory):
    """The paper example with its arms (gravity along +Z0, as drawn), recorded and read back."""
    outcome = run(paper, gravity_mps2=(0.0, 0.0, 9.80665))
    path = record_solve(tmp_path_factory.mktemp("arms") / "paper.rrd", outcome)
    return outcome.arms, outcome.statics, read_rrd(path)


def test_the_urdf_has_a_visual_on_every_link_but_the_root(paper):
    """Every link below the root `object` (the part, drawn once by the scene) has a visual."""
    urdf = FixtureArms.from_scenario(paper).urdfs[0]
    links = _links(urdf)
    assert set(links) == {"object", *LINKS}
    assert links["object"] == []
    for link in LINKS:
        assert links[link], link
        for visual in links[link]:
            assert visual.find("geometry/box") is not None or visual.find(
                "geometry/cylinder") is not None


def test_pinocchio_loads_every_visual(paper):
    """pin.buildGeomFromUrdfString gives one box or cylinder per <visual>, with its size."""
    arms = FixtureArms.from_scenario(paper)
    links = _links(arms.urdfs[0])
    geometry = visual_model(arms.models[0], arms.urdfs[0])
    visuals = [v for link in links.values() for v in link]
    assert len(geometry.geometryObjects) == len(visuals)
    for obj, visual in zip(geometry.geometryObjects, visuals):
        box, cylinder = visual.find("geometry/box"), visual.find("geometry/cylinder")
        if box is not None:
            sizes = [float(v) for v in box.get("size").split()]
            np.testing.assert_allclose(2 * np.asarray(obj.geometry.halfSide), sizes)
        else:
            assert obj.geometry.radius == pytest.approx(float(cylinder.get("radius")))
            assert 2 * obj.geometry.halfLength == pytest.approx(float(cylinder.get("length")))


def test_rerun_loads_the_urdf_with_a_visual_on_every_link(paper, tmp_path):
    """rerun.urdf finds visual geometry on every link and logs them as boxes and cylinders."""
    urdf = FixtureArms.from_scenario(paper).urdfs[0]
    (tmp_path / "arm.urdf").write_text(urdf)
    tree = rr.urdf.UrdfTree.from_file_path(tmp_path / "arm.urdf")
    for link in LINKS:
        assert tree.get_visual_geometry_paths(link), link
    rec = rr.RecordingStream("urdf-test")
    rec.save(tmp_path / "urdf.rrd")
    tree.log_urdf_to_recording(rec)
    rec.disconnect()
    data = read_rrd(tmp_path / "urdf.rrd")
    drawn = {e.rsplit("/", 1)[1] for e, c in data.items()
             if "Boxes3D:half_sizes" in c or "Cylinders3D:radii" in c}
    assert drawn == {v.get("name") for link in _links(urdf).values() for v in link}


def test_every_logged_body_is_where_pinocchio_places_it(armed):
    """Each body: exact placement equal to Pinocchio's oMg to 1e-9, Transform3D to 1e-6."""
    arms, statics, data = armed
    reference = _reference(arms, statics)
    count = 0
    for clamp, bodies in reference.items():
        for body, T in bodies.items():
            entity = f"fixture/{clamp}/arm/{body}"
            ((_, exact),) = data[entity]["placement"]
            np.testing.assert_allclose(exact.reshape(4, 4), T, rtol=0, atol=1e-9)
            ((_, p),) = data[entity]["Transform3D:translation"]
            ((_, R),) = data[entity]["Transform3D:mat3x3"]
            np.testing.assert_allclose(p[0], T[:3, 3], atol=1e-6)
            np.testing.assert_allclose(mat3x3(R[0]), T[:3, :3], atol=1e-6)
            count += 1
    assert count == 8 * 8  # eight bodies on each of the eight arms


def test_the_felt_touches_the_part_where_the_pad_frame_is(armed):
    """The felt's front face (its centre + t/2 along its normal) is the statics' pad point."""
    arms, statics, data = armed
    t = arms.parameters[0].felt_thickness_m
    for i, clamp in enumerate(arms.names):
        ((_, exact),) = data[f"fixture/{clamp}/arm/felt"]["placement"]
        T = exact.reshape(4, 4)
        np.testing.assert_allclose(T[:3, 3] + T[:3, 2] * t / 2, statics.pad_position_m[i],
                                   atol=1e-12)


def test_arms_are_coloured_by_pressure_against_supply(armed):
    """The structure of an arm over the supply is red, the others follow the pressure ramp;
    the piston rod and the felt keep their own colours."""
    arms, statics, data = armed
    expected = pressure_rgb(statics.pressure_Pa, statics.supply_pressure_Pa)
    over = statics.pressure_Pa > statics.supply_pressure_Pa
    assert over.any() and not over.all()
    for i, clamp in enumerate(arms.names):
        for body, kind in (("lever_bar", "Boxes3D"), ("cylinder_body", "Cylinders3D")):
            ((_, colour),) = data[f"fixture/{clamp}/arm/{body}"][f"{kind}:colors"]
            assert _rgb(colour[0]) == list(expected[i])
            assert (_rgb(colour[0]) == list(OVER_SUPPLY_RGB)) == over[i]
        ((_, rod),) = data[f"fixture/{clamp}/arm/piston_rod"]["Cylinders3D:colors"]
        assert _rgb(rod[0]) == [204, 209, 217]  # the URDF's steel


def test_a_rolling_sequence_moves_the_arms(experiment, tmp_path):
    """Per angle: each moving body at Pinocchio's placement for statics(theta); the bodies on the
    mount never move in the object frame, so they are static; pressures logged per angle."""
    arms = FixtureArms.from_scenario(experiment)
    outcomes = run_many(experiment, rolling_loads(experiment, ANGLES), arms=arms)
    for o, g in zip(outcomes, roll_gravity(experiment.load.gravity_mps2, ANGLES)):
        np.testing.assert_allclose(o.statics.gravity_mps2, g)
    path = record_sequence(tmp_path / "roll.rrd", "angle", ANGLES, outcomes, roll_deg=ANGLES)
    data = read_rrd(path)
    clamp = arms.names[0]
    rows = data[f"fixture/{clamp}/arm/felt"]["placement"]
    assert [t["angle_deg"] for t, _ in rows] == list(np.rint(ANGLES).astype(int))
    logged = np.array([v.reshape(4, 4) for _, v in rows])
    expected = np.array([_reference(arms, o.statics)[clamp]["felt"] for o in outcomes])
    np.testing.assert_allclose(logged, expected, rtol=0, atol=1e-9)
    assert np.ptp(logged[:, :3, 3], axis=0).max() > 1e-6  # scrubbing the angle moves the pad
    ((times, _),) = data[f"fixture/{clamp}/arm/cylinder_body"]["placement"]
    assert times == {}  # fixed to the ring
    for i, name in enumerate(arms.names):
        entity = next(e for e in data if e.startswith("signals/pressure/") and e.endswith(name))
        _, p = series(data, entity, "angle_deg")
        np.testing.assert_allclose(p, [o.statics.pressure_Pa[i] for o in outcomes], atol=1e-9)
