"""The Python module on the shipped sample and, with MIEN_DATA, on real data (HELEN, London)."""
import os
import pathlib

import numpy as np
import pytest

import mien

SOURCE = pathlib.Path(os.environ.get("MIEN_SOURCE", pathlib.Path(__file__).parents[2]))
SAMPLE = SOURCE / "data" / "samples" / "london_010_neutral.jpg"
ASTRONAUT = SOURCE / "data" / "samples" / "astronaut.png"
DATA = os.environ.get("MIEN_DATA")
needs_data = pytest.mark.skipif(not DATA, reason="MIEN_DATA is unset")


def test_version_matches_the_project():
    cmake = (SOURCE / "CMakeLists.txt").read_text()
    assert f"project(mien VERSION {mien.__version__} " in cmake
    assert mien.git_commit


def test_pts_round_trip(tmp_path):
    points = np.array([[10.5, 20.25], [30.0, 40.125], [1e3, 2e3]])
    mien.write_pts(str(tmp_path / "a.pts"), points)
    back = mien.read_pts(str(tmp_path / "a.pts"))
    assert back.shape == (3, 2)
    np.testing.assert_allclose(back, points, atol=1e-3)


def test_errors_are_exceptions_with_the_tools_messages(tmp_path):
    bad = tmp_path / "bad.pts"
    bad.write_text("version: 1\nn_points: 2\n{\n1 2\n")
    with pytest.raises(mien.FormatError, match="bad.pts"):
        mien.read_pts(str(bad))
    with pytest.raises(OSError, match="missing.pts"):
        mien.read_pts(str(tmp_path / "missing.pts"))
    with pytest.raises(ValueError, match="n x 2"):
        mien.write_pts(str(tmp_path / "x.pts"), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="no_such"):
        mien.load_fap_table().apply(np.zeros((68, 2)), "no_such")


def test_fit_expressions_warp_and_portrait_on_the_sample():
    photo = mien.read_image(str(SAMPLE))
    assert photo.dtype == np.uint8 and photo.ndim == 3 and photo.shape[2] == 3
    landmarker = mien.Landmarker()
    boxes = landmarker.detect(photo)
    assert len(boxes) >= 1
    # x, y, w, h, roll, and 0: the first cascade found the face.
    assert len(boxes[0]) == 6 and boxes[0][5] == 0
    neutral = landmarker.fit(photo)
    assert neutral.shape == (68, 2)
    # The fit from the detector's own box is the same fit.
    largest = max(boxes, key=lambda b: b[2] * b[3])
    np.testing.assert_allclose(landmarker.fit(photo, largest), neutral, atol=1e-6)
    # The paper's profile search finds the same face within a tenth of the eye distance.
    profile = landmarker.fit(photo, search="profile")
    eyes = np.linalg.norm(neutral[45] - neutral[36])
    assert np.linalg.norm(profile - neutral, axis=1).mean() < 0.1 * eyes
    with pytest.raises(ValueError, match="search method"):
        landmarker.fit(photo, search="sideways")
    table = mien.load_fap_table()
    assert "happy" in table.expressions
    # eq 8: the mouth corners (48, 54) move apart, twice as far at mu 2 as at mu 1.
    width = lambda s: s[54, 0] - s[48, 0]
    happy1 = table.apply(neutral, "happy", 1.0)
    happy2 = table.apply(neutral, "happy", 2.0)
    assert width(happy1) > width(neutral)
    assert width(happy2) - width(neutral) == pytest.approx(2 * (width(happy1) - width(neutral)), rel=0.02)
    warped = mien.warp(photo, neutral, happy1)
    assert warped.shape == photo.shape
    assert np.abs(warped.astype(int) - photo.astype(int)).mean() > 0.1
    portrait = mien.stylize(warped)
    assert portrait.shape == photo.shape


def test_synthesise_is_mien_portraits_expression_and_fit_takes_the_tools_options():
    photo = mien.read_image(str(SAMPLE))
    landmarker = mien.Landmarker()
    neutral = landmarker.fit(photo, start_scales=[0.8, 1.25])
    # Start sizes tried only above a cost no fit reaches: the plain fit.
    np.testing.assert_allclose(landmarker.fit(photo, start_scales=[0.8, 1.25], start_scales_above=1e6),
                               landmarker.fit(photo), atol=1e-9)
    assert landmarker.fit(photo, second_opinion_above=1e6).shape == (68, 2)
    # The astronaut's fit looks like a face: nothing to rescue, with the rescue on or off.
    np.testing.assert_allclose(landmarker.fit(photo, rescue_above=0.0), landmarker.fit(photo), atol=1e-9)
    with pytest.raises(ValueError, match="rescue_above"):
        landmarker.fit(photo, rescue_above=-1.0)
    # The detector's largest box on the astronaut is on her suit: its fit looks like no face and
    # is passed over for her face; without the rejection it is kept.
    astronaut = mien.read_image(str(ASTRONAUT))
    face = landmarker.fit(astronaut)
    suit = landmarker.fit(astronaut, reject_above=0.0, second_opinion_above=0.0)
    assert 120 < face[:, 0].mean() < 320 and face[:, 1].mean() < 260
    assert not (120 < suit[:, 0].mean() < 320 and suit[:, 1].mean() < 260)
    with pytest.raises(ValueError, match="reject_above"):
        landmarker.fit(photo, reject_above=-1.0)
    once = landmarker.fit(photo, cascade_restarts=0)
    assert once.shape == (68, 2) and np.abs(once - landmarker.fit(photo)).max() > 0
    with pytest.raises(ValueError, match="cascade_restarts"):
        landmarker.fit(photo, cascade_restarts=-1)
    with pytest.raises(ValueError, match="start_scales"):
        landmarker.fit(photo, start_scales=[9.0])
    happy, points = mien.synthesise(photo, neutral, "happy")
    assert happy.shape == photo.shape and points.shape == (68, 2)
    np.testing.assert_allclose(points, mien.load_fap_table().apply(neutral, "happy"), atol=1e-6)
    # Its textures change the picture beyond the geometry alone: teeth in the opened mouth.
    geometry, _ = mien.synthesise(photo, neutral, "happy", texture="none")
    mouth = points[48:60]
    x0, y0 = mouth.min(axis=0).astype(int)
    x1, y1 = mouth.max(axis=0).astype(int)
    luma = lambda im: im[y0:y1, x0:x1].astype(float).mean()
    assert luma(happy) > luma(geometry) + 5
    # The finer mesh around the eyes changes the closing lids, not the landmarks.
    sleepy, sleepy_points = mien.synthesise(photo, neutral, "sleepy")
    plain, plain_points = mien.synthesise(photo, neutral, "sleepy", plain_mesh=True)
    np.testing.assert_array_equal(sleepy_points, plain_points)
    eyes = sleepy_points[36:48]
    ex0, ey0 = eyes.min(axis=0).astype(int) - 10
    ex1, ey1 = eyes.max(axis=0).astype(int) + 10
    assert np.abs(sleepy[ey0:ey1, ex0:ex1].astype(int) - plain[ey0:ey1, ex0:ex1]).max() > 0
    # Below the eyes the two meshes' triangles differ a little (Delaunay over other points), the
    # moves alike: at most a few grey levels on a few pixels (0.2% of them with the model of
    # 2026-12-22, fifth session; where the triangles differ depends on the fitted points).
    below = np.abs(sleepy[ey1 + 40:].astype(int) - plain[ey1 + 40:])
    assert below.max() <= 3 and (below > 0).mean() < 0.005, (below.max(), (below > 0).mean())
    with pytest.raises(ValueError, match="texture mode"):
        mien.synthesise(photo, neutral, "happy", texture="paint")
    with pytest.raises(ValueError, match="outside the photo"):
        mien.synthesise(photo, neutral + 5000, "happy")
    with pytest.raises(ValueError, match="5 points"):
        mien.synthesise(photo, neutral[:5], "happy")


def test_constant_images_stay_constant():
    grey = np.full((120, 160, 3), 77, np.uint8)
    assert (mien.stylize(grey) == 77).all()


def test_portrait_metrics_of_the_sample():
    photo = mien.read_image(str(SAMPLE))
    points = mien.Landmarker().fit(photo)
    unchanged = mien.portrait_metrics(photo, photo, points)
    assert unchanged["tone_shift"] == 0 and unchanged["halo_fraction"] == 0
    assert abs(unchanged["flat_texture"] - 1) < 1e-6 and abs(unchanged["edge_contrast"] - 1) < 1e-6
    drawn = mien.portrait_metrics(photo, mien.stylize(photo), points)
    assert drawn["tone_shift"] <= 3 and drawn["flat_texture"] < 0.5 and drawn["edge_contrast"] >= 1
    with pytest.raises(ValueError, match="one size"):
        mien.portrait_metrics(photo, photo[:100], points)


@needs_data
def test_nme_on_held_out_helen_faces():
    import sys
    sys.path.insert(0, str(SOURCE / "python" / "examples"))
    from ced import held_out_errors  # the example's own loop, so that both measure alike

    errors = held_out_errors(DATA, 20)
    assert len(errors) == 20
    # The largest detection, a miss counted as infinite. NME over the outer eye corners: the
    # shipped model's median on held-out HELEN faces is about 0.045.
    assert np.isfinite(errors).mean() >= 0.6, errors  # 15 of 20 found, 2026-12-15
    assert np.median(errors) < 0.08, errors
    truth = mien.read_pts(str(sorted((pathlib.Path(DATA) / "helen68" / "trainset").glob("*.pts"))[0]))
    assert mien.nme(truth, truth) == 0.0


@needs_data
def test_learn_a_table_from_london():
    table = mien.learn_fap_table([str(pathlib.Path(DATA) / "london")], scheme="ibug68-extended")
    assert table.expressions == ["happy"]
    neutral = mien.read_pts(str(pathlib.Path(DATA) / "london" / "neutral" / "001.pts"))
    happy = table.apply(neutral, "happy")
    assert happy[54, 0] - happy[48, 0] > neutral[54, 0] - neutral[48, 0]
    # A frontal studio face is not foreshortened: eq 8 as printed, to the bit.
    np.testing.assert_array_equal(happy, table.apply(neutral, "happy", foreshorten=False))


@needs_data
def test_a_wink_learned_from_lids_found_in_the_photos_shuts_one_eye(tmp_path):
    yale = pathlib.Path(DATA) / "yale"
    rows = ["image,subject,expression"]
    for s in range(1, 13):
        for e in ("normal", "wink"):
            rows.append(f"{yale}/subject{s:02d}_{e}.png,subject{s:02d},{e}")
    manifest = tmp_path / "winks.csv"
    manifest.write_text("\n".join(rows) + "\n")
    neutral = mien.read_pts(str(pathlib.Path(DATA) / "london" / "neutral" / "001.pts"))

    def lids_down(table):  # each eye's upper lid move (px, +y): the photo's left eye, then right
        wink = table.apply(neutral, "wink")
        return [float((wink[i, 1] - neutral[i, 1]).sum()) for i in ([37, 38], [43, 44])]

    given = lids_down(mien.learn_fap_table([str(manifest)]))
    found = lids_down(mien.learn_fap_table([str(manifest)], refine_lids=["wink"]))
    # Every Yale wink shuts the photo's right eye: from the photos it closes far more than the left.
    assert found[1] > 1.5 * found[0], (given, found)
    assert found[1] / found[0] > given[1] / given[0], (given, found)


@needs_data
def test_the_ced_example_draws_its_plot(tmp_path):
    pytest.importorskip("matplotlib")
    import subprocess
    import sys
    out = tmp_path / "ced.png"
    run = subprocess.run([sys.executable, str(SOURCE / "python" / "examples" / "ced.py"), DATA,
                          str(out), "10"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert out.stat().st_size > 10000
    assert "10 faces" in run.stdout
