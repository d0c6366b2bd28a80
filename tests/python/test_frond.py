"""The Python module against the frond program: the same numbers for the same inputs, arrays of
the documented shapes, frond.Error for every bad input. Run by ctest (tests/python/tests.cmake)
with the module on PYTHONPATH and FROND_BIN naming the frond program."""
import math
import os
import subprocess

import numpy as np
import pytest

import frond

FROND = os.environ["FROND_BIN"]


def cli_trace(tmp_path, *args):
    out = tmp_path / "trace.csv"
    subprocess.run([FROND, "trace", "--csv", str(out), *args], check=True, capture_output=True)
    return np.genfromtxt(out, delimiter=",", names=True)


def assert_same_as_csv(rows, csv):
    assert rows.dtype.names == csv.dtype.names
    assert list(rows.dtype.names) == frond.TRACE_COLUMNS
    assert len(rows) == len(csv)
    # t is a double the CSV prints to 9 significant digits: equal once printed the same way.
    printed_t = np.array([float("%.9g" % t) for t in rows["t"]])
    np.testing.assert_array_equal(printed_t, csv["t"], err_msg="t")
    for name in rows.dtype.names[1:]:
        # Every other column is a float32 (or a count) the CSV prints to 9 significant digits,
        # which reads back to the same float32: bit for bit, not within a tolerance.
        np.testing.assert_array_equal(rows[name], csv[name].astype(rows[name].dtype), err_msg=name)


def test_trace_equals_frond_trace_csv(tmp_path):
    rows = frond.trace(1.0, wind=(1.0, 0.0, 0.3))
    assert_same_as_csv(rows, cli_trace(tmp_path, "--wind", "1,0,0.3", "--seconds", "1"))


def test_trace_of_a_field_plant_equals_frond_trace_plant(tmp_path):
    rows = frond.trace(0.5, plant=4, plants=9, wind=(0.8, 0.0, 0.0))
    assert_same_as_csv(rows, cli_trace(tmp_path, "--plants", "9", "--plant", "4", "--wind", "0.8,0,0",
                                       "--seconds", "0.5"))


def test_trace_with_a_push_and_a_grammar_plant_equals_the_cli(tmp_path):
    grammar = os.path.join(os.environ["FROND_SOURCE_DIR"], "plants", "herb.lsys")
    rows = frond.trace(0.5, plant_file=grammar, wind=(0.0, 0.0, 0.0),
                       pushes=[(0.1, 0.3, 0.0, 0.2, 0.0, 3.0, 0.0, 0.0)])
    csv = cli_trace(tmp_path, "--model", grammar, "--wind", "0,0,0", "--seconds", "0.5",
                    "--push", "0.1,0.3,0,0.2,0,3,0,0")
    assert_same_as_csv(rows, csv)
    assert rows["push_fx"].max() == pytest.approx(3.0)


# Each wind and force option of FieldDesc reaches the trace as its flag does: bit for bit the
# CSV, and unlike the trace without it (so the option is not dropped on the way).
@pytest.mark.parametrize("desc,flags,differs", [
    (dict(random_wind=True, wind_seed=7), ["--random-wind", "--wind-seed", "7"], "wind_z"),
    (dict(cut_at=0.4), ["--cut-at", "0.4"], "wind_x"),
    (dict(rain_rate=3000.0), ["--rain", "3000"], "rain_hits"),
])
def test_wind_and_force_options_equal_their_flags(tmp_path, desc, flags, differs):
    rows = frond.trace(0.6, wind=(0.8, 0.0, 0.2), **desc)
    assert_same_as_csv(rows, cli_trace(tmp_path, "--wind", "0.8,0,0.2", "--seconds", "0.6", *flags))
    plain = frond.trace(0.6, wind=(0.8, 0.0, 0.2))
    assert not np.array_equal(rows[differs], plain[differs]), differs


def test_the_wind_seed_chooses_the_random_walk():
    one = frond.trace(0.5, random_wind=True, wind=(0.8, 0.0, 0.0))  # the default seed, 1
    seven = frond.trace(0.5, random_wind=True, wind_seed=7, wind=(0.8, 0.0, 0.0))
    assert not np.array_equal(one["wind_x"], seven["wind_x"])
    np.testing.assert_array_equal(one, frond.trace(0.5, random_wind=True, wind_seed=1, wind=(0.8, 0.0, 0.0)))


def test_matrices_have_one_3x4_per_segment_and_move_in_wind():
    field = frond.Field(plants=4, wind=(1.0, 0.0, 0.0))
    still = field.matrices()
    assert still.shape == (field.segment_count, 3, 4)
    assert still.dtype == np.float32
    assert sum(field.plant_segments(p) for p in range(field.plant_count)) == field.segment_count
    field.step(60)
    moved = field.matrices()
    assert field.steps == 60
    assert field.time == pytest.approx(60 * field.dt)
    assert np.abs(moved - still).max() > 1e-3  # half a second of wind 1 bends every plant


def test_skinning_the_mesh_with_the_matrices_moves_the_stem_tip_where_the_trace_says():
    field = frond.Field(plants=1, wind=(1.0, 0.0, 0.0))
    field.step(120)
    mesh = field.mesh(0)
    n = len(mesh["segments"])
    assert mesh["positions"].shape == (n, 3) and mesh["normals"].shape == (n, 3)
    assert mesh["indices"].shape[1] == 3 and mesh["indices"].max() < n
    assert mesh["segments"].max() < field.plant_segments(0)
    m = field.matrices()[field.segment_base(0) + mesh["segments"]]   # (n, 3, 4)
    rest = np.concatenate([mesh["positions"], np.ones((n, 1), np.float32)], axis=1)
    skinned = np.einsum("nij,nj->ni", m, rest)
    assert np.abs(skinned - mesh["positions"]).max() > 0.01  # a second of wind 1 bends it
    # The highest skinned stem vertex lies near the traced stem tip: the tip is the centre line's
    # end and the vertices ring it at the stem's radius, 2 mm at the top (a third of the base's 6).
    tip = field.sample(0)
    stem = field.rest(0)["kind"][mesh["segments"]] == frond.STEM
    top = skinned[stem][np.argmax(skinned[stem][:, 1])]
    assert np.linalg.norm(top - [tip["stem_tip_x"], tip["stem_tip_y"], tip["stem_tip_z"]]) < 0.005


def test_the_same_inputs_give_the_same_motion():
    a, b = frond.Field(plants=3, wind=(0.7, 0, 0.2)), frond.Field(plants=3, wind=(0.7, 0, 0.2))
    a.step(30)
    b.step(30)
    np.testing.assert_array_equal(a.matrices(), b.matrices())


def test_rest_data_describe_the_skeleton():
    field = frond.Field()
    rest = field.rest(0)
    assert len(rest) == field.plant_segments(0)
    assert rest["parent"][0] == -1  # the anchor
    assert set(rest["kind"][1:]) <= {frond.STEM, frond.LEAF}
    assert (rest["parent"][1:] < np.arange(1, len(rest))).all()  # parents first
    assert (rest["length"][1:] > 0).all()
    np.testing.assert_allclose(np.linalg.norm(rest["frame"], axis=1), 1.0, atol=1e-5)


def test_a_wind_set_mid_run_reaches_the_next_step():
    field = frond.Field(wind=(0.0, 0.0, 0.0))
    field.step(10)
    field.set_wind([1.2, 0.0, 0.0])
    field.step(1)
    assert field.sample(0)["wind_x"] == pytest.approx(1.2)


@pytest.mark.parametrize("desc,text", [
    (dict(segments=0), "segments"),
    (dict(plants=-1), "plants"),
    (dict(dt=math.nan), "dt"),
    (dict(wind=(1.0, 2.0)), "wind"),
    (dict(wind=(math.nan, 0.0, 0.0)), "wind"),
    (dict(plant_file="/no/such/plant.glb"), "/no/such/plant.glb"),
    (dict(layout="hexagonal"), "layout"),
    (dict(pushes=[(0, 1, 0, 0)]), "pushes"),
    (dict(spheres=[(0, 0, 0, 0, 1, 0, 0, 0, -0.1)]), "radius"),
    (dict(bogus=1), "bogus"),
    (dict(cut_at=math.nan), "cutAt"),
    (dict(cut_at=-0.5), "cutAt"),
    (dict(rain_rate=-1.0), "rainRate"),
    (dict(rain_rate=math.nan), "rainRate"),
    (dict(wind_seed=-1), "wind_seed"),
])
def test_bad_input_raises_frond_error_naming_it(desc, text):
    with pytest.raises(frond.Error, match=text) as caught:
        frond.Field(**desc)
    assert caught.value.code > 0
    assert "\n" not in str(caught.value)


def test_bad_calls_on_a_field_raise_and_leave_it_as_it_was():
    field = frond.Field(plants=2)
    field.step(5)
    before = field.matrices()
    for call in (lambda: field.set_wind([math.inf, 0, 0]), lambda: field.set_wind([1, 2]),
                 lambda: field.step(-1), lambda: field.sample(2), lambda: field.rest(7),
                 lambda: field.placement(2)):
        with pytest.raises(frond.Error):
            call()
    np.testing.assert_array_equal(field.matrices(), before)
    assert field.steps == 5
    with pytest.raises(TypeError):  # not a sequence of numbers: pybind11's own error
        field.set_wind("north")


def test_version_is_frond_version():
    out = subprocess.run([FROND, "--version"], check=True, capture_output=True, text=True).stdout
    assert frond.__version__ in out
