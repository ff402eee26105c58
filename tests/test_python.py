#!/usr/bin/python3
"""Tests of the pvcast Python module against the CLI: the same lines, the same images, the CLI's error messages.

ctest runs one group per test (python.keywords, .lines, .images, .gil, .convert, .errors, .agree, .vtk, .hostile,
.series, .solids, .observer) with PYTHONPATH at
build/python and PVCAST_CLI at the pvcast executable; it exits 77 (skipped) when the module cannot be imported.
"""
import math
import os
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_python_common import (MOVING_CENTER, STUART, STUART_MAX_VOXELS, Lines, cli, cli_error,  # noqa: E402
                                max_voxel_distance, moving_center_acceleration, read_vtk_lines, skip, workdir)

try:
    import numpy as np
    import pvcast
except ImportError as e:
    skip("cannot import the pvcast module (%s) from PYTHONPATH=%s" % (e, os.environ.get("PYTHONPATH", "")))

STUART_DIMS = (40, 24, 36)
MC_DIMS = (24, 24, 30)


def same_file(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def check_lines_equal_cli(lines, cli_args, d, name):
    """The module's lines, written as the CLI writes them, equal the CLI's file byte for byte, and parse the same."""
    ref = os.path.join(d, name + "-cli.vtk")
    mine = os.path.join(d, name + "-py.vtk")
    cli("extract", *cli_args, "-o", ref)
    lines.write_vtk(mine)
    assert same_file(ref, mine), "%s: the module's lines differ from `pvcast extract %s`" % (name, " ".join(cli_args))
    r, m = read_vtk_lines(ref), Lines.from_module(lines)
    assert np.array_equal(r.points, m.points) and r.canonical() == m.canonical()  # the file lists vertices first
    assert np.array_equal(r.cls, m.cls) and np.array_equal(r.swirl, m.swirl) and np.array_equal(r.residual, m.residual)
    return r


def test_lines():
    d = workdir("py-lines")
    # Stuart, w = a: three lines at y = 0 (two vortex corelines, one saddle line), in float32 and float64.
    v, spacing, origin = pvcast.generate("stuart", dims=STUART_DIMS)
    assert v.shape == (36, 24, 40, 3) and v.dtype == np.float32
    lines = pvcast.extract(v, spacing=spacing, origin=origin)
    dims = ["--dims"] + list(STUART_DIMS)
    check_lines_equal_cli(lines, ["stuart"] + dims, d, "stuart-a")
    assert len(lines) == 3 and sorted(set(lines.line_class.tolist())) == [0, 1]
    dist = max_voxel_distance(lines.points, spacing, STUART)
    assert dist < STUART_MAX_VOXELS, "Stuart lines %.4g voxel from the exact ones" % dist
    for variant, arr in (("float64", v.astype(np.float64)),
                         ("non-contiguous", np.concatenate([v, v], axis=-1)[..., :3]),
                         ("Fortran order", np.asfortranarray(v))):
        other = pvcast.extract(arr, spacing=spacing, origin=origin)
        assert np.array_equal(other.points, lines.points) and np.array_equal(other.offsets, lines.offsets), variant
    # By name, as the CLI's input, and the swirl threshold: the cores swirl at 2/3, the saddle line not at all.
    assert np.array_equal(pvcast.extract("stuart", dims=STUART_DIMS).points, lines.points)
    cores = pvcast.extract(v, spacing=spacing, origin=origin, min_swirl=0.5)
    assert len(cores) == 2 and (cores.line_class == 1).all() and (cores.swirl >= 0.5).all()
    assert len(cores.points) == int((lines.swirl >= 0.5).sum())

    # Moving center, w = b, and w = a second array (the exact acceleration, as a raw file for the CLI).
    v, spacing, origin = pvcast.generate("moving-center", dims=MC_DIMS)
    lines = pvcast.extract(v, spacing=spacing, origin=origin, w="b")
    check_lines_equal_cli(lines, ["moving-center", "--dims"] + list(MC_DIMS) + ["--w", "b"], d, "mc-b")
    assert len(lines) == 1 and max_voxel_distance(lines.points, spacing, MOVING_CENTER) < 0.01
    u = moving_center_acceleration(MC_DIMS, spacing, origin)
    raw_v, raw_u = os.path.join(d, "mc-v.raw"), os.path.join(d, "mc-u.raw")
    v.tofile(raw_v)
    u.tofile(raw_u)
    lines = pvcast.extract(v, spacing=spacing, origin=origin, w=u)
    geometry = ["--dims"] + list(MC_DIMS) + ["--spacing"] + list(spacing) + ["--origin"] + list(origin)
    check_lines_equal_cli(lines, [raw_v] + geometry + ["--w", raw_u], d, "mc-file")
    assert len(lines) == 1 and max_voxel_distance(lines.points, spacing, MOVING_CENTER) < 0.01


PVCC = """<?xml version="1.0"?>
<PVCameraConfiguration description="ParaView camera configuration" version="1.0">
  <Proxy group="views" type="RenderView" id="1" servers="21">
%s
  </Proxy>
</PVCameraConfiguration>
"""


def pvcc_text(position, focal, up, angle):
    def prop(name, values):
        els = "".join('<Element index="%d" value="%r"/>' % (i, float(x)) for i, x in enumerate(values))
        return '    <Property name="%s" id="1.%s" number_of_elements="%d">%s</Property>' % (name, name, len(values), els)
    return "\n".join([prop("CameraPosition", position), prop("CameraFocalPoint", focal), prop("CameraViewUp", up),
                      prop("CenterOfRotation", focal), prop("CameraViewAngle", [angle]),
                      prop("CameraParallelScale", [1]), prop("CameraParallelProjection", [0])])


def test_images():
    d = workdir("py-images")
    v, spacing, origin = pvcast.generate("stuart", dims=STUART_DIMS)
    view = dict(width=96, height=64, camera_position=(-1.5, -9, 4.2), fov=32)
    args = ["--width", 96, "--height", 64, "--camera-position", -1.5, -9, 4.2, "--fov", 32, "--backend", "cpu"]
    ref = os.path.join(d, "cli.png")
    cli("render", "stuart", "--dims", *STUART_DIMS, *args, "-o", ref)
    img = pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", **view)
    assert img.shape == (64, 96, 4) and img.dtype == np.uint8
    assert np.array_equal(img, pvcast.read_png(ref)), "the module's frame differs from `pvcast render`"
    pvcast.write_png(os.path.join(d, "py.png"), img)
    assert same_file(ref, os.path.join(d, "py.png"))
    # DVR and spheres, by name.
    ref2 = os.path.join(d, "cli-dvr.png")
    cli("render", "stuart", "--dims", *STUART_DIMS, *args, "--dvr", "on", "--tubes", "sphere", "-o", ref2)
    img2 = pvcast.render("stuart", dims=STUART_DIMS, backend="cpu", dvr=True, tubes="sphere", **view)
    assert np.array_equal(img2, pvcast.read_png(ref2))
    assert not np.array_equal(img, img2)
    # Colouring by swirl through a colormap and range, cores only, DVR colours, and a ParaView camera file.
    pvcc = os.path.join(d, "view.pvcc")
    with open(pvcc, "w") as f:
        f.write(PVCC % pvcc_text((-1.5, -9, 4.2), (-1.5, 0, 2), (0, 0, 1), 32))
    colour = ["--color-by", "swirl", "--colormap", "magma", "--color-range", 0.1, 0.6, "--show", "cores",
              "--dvr", "on", "--dvr-colormap", "cividis", "--dvr-opacity", 0.1]
    ref4 = os.path.join(d, "cli-colour.png")
    cli("render", "stuart", "--dims", *STUART_DIMS, "--width", 96, "--height", 64, "--backend", "cpu",
        "--camera", pvcc, *colour, "-o", ref4)
    img4 = pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", width=96, height=64, camera=pvcc,
                         color_by="swirl", colormap="magma", color_range=(0.1, 0.6), show="cores", dvr=True,
                         dvr_colormap="cividis", dvr_opacity=0.1)
    assert np.array_equal(img4, pvcast.read_png(ref4)), "the module's coloured frame differs from `pvcast render`"
    assert not np.array_equal(img4, pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", width=96,
                                                  height=64, camera=pvcc, dvr=True))

    # A container, paged out of core in a 3 MiB budget, against the CLI's paged render of the same file; a second
    # frame of one Renderer session equals a fresh render of that view.
    pvb = os.path.join(d, "stuart.pvb")
    cli("convert", "stuart", "--dims", *STUART_DIMS, "-o", pvb)
    ref3 = os.path.join(d, "cli-paged.png")
    cli("render", pvb, *args, "--vram-budget", 3, "--host-cache", 1, "-o", ref3)
    c = pvcast.open(pvb)
    assert c.dims == STUART_DIMS
    r = pvcast.Renderer(c, backend="cpu", vram_budget=3, host_cache=1)
    paged = r.render(**view)
    assert r.stats["paged"] and r.stats["passes"] > 1, r.stats
    assert np.array_equal(paged, pvcast.read_png(ref3))
    assert np.array_equal(paged, img), "the container's frame differs from the dense one"
    other = dict(view, camera_position=(2, -8, 5))
    second = r.render(**other)
    assert np.array_equal(second, pvcast.render(c, backend="cpu", vram_budget=3, host_cache=1, **other))
    assert not np.array_equal(second, paged)


def test_gil():
    """A render releases the GIL: another Python thread keeps running while it works."""
    v, spacing, origin = pvcast.generate("stuart", dims=STUART_DIMS)
    ticks, done = [0], threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    # 480x360: long enough to tell on an idle machine too (160x120 took 0.09 s once the mask got faster).
    pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", width=480, height=360, skip="none")
    seconds = time.perf_counter() - t0
    done.set()
    t.join()
    # Holding the GIL, the counter could not run at all while the frame renders; released, it runs, if slowly on
    # two busy cores.
    assert seconds > 0.1, "the frame was too short to tell (%.3f s)" % seconds
    assert ticks[0] >= 20, "the other thread ran %d times in %.2f s" % (ticks[0], seconds)


def test_convert():
    d = workdir("py-convert")
    v, spacing, origin = pvcast.generate("stuart", dims=STUART_DIMS)
    mine, ref = os.path.join(d, "py.pvb"), os.path.join(d, "cli.pvb")
    cli("convert", "stuart", "--dims", *STUART_DIMS, "-o", ref)
    st = pvcast.convert(v, mine, spacing=spacing, origin=origin)
    assert st["leaves"] > 0 and 0 < st["active_fraction"] < 1
    # Same bricks and mask: the CLI extracts byte-identical lines from both, and renders identical frames.
    a, b = os.path.join(d, "py.vtk"), os.path.join(d, "cli.vtk")
    cli("extract", mine, "-o", a)
    cli("extract", ref, "-o", b)
    assert same_file(a, b)
    pa, pb = os.path.join(d, "py.png"), os.path.join(d, "cli.png")
    cli("render", mine, "--width", 64, "--height", 48, "--backend", "cpu", "-o", pa)
    cli("render", ref, "--width", 64, "--height", 48, "--backend", "cpu", "-o", pb)
    assert same_file(pa, pb)
    # The module's extraction of a container (slab by slab) finds the CLI's lines (extracted from the whole grid).
    assert Lines.from_module(pvcast.extract(pvcast.open(ref))).canonical() == read_vtk_lines(b).canonical()
    # w = a second array (the CLI with the same w as a raw file: the same container, by its lines).
    mv, ms, mo = pvcast.generate("moving-center", dims=MC_DIMS)
    u = moving_center_acceleration(MC_DIMS, ms, mo)
    raw_v, raw_u = os.path.join(d, "v.raw"), os.path.join(d, "u.raw")
    mv.tofile(raw_v)
    u.tofile(raw_u)
    cli("convert", raw_v, "--dims", *MC_DIMS, "--spacing", *ms, "--origin", *mo, "--w", raw_u, "-o", ref)
    pvcast.convert(mv, mine, spacing=ms, origin=mo, w=u)
    cli("extract", mine, "-o", a)
    cli("extract", ref, "-o", b)
    assert same_file(a, b) and len(read_vtk_lines(b).cells) == 1
    geometry = ["--dims"] + list(STUART_DIMS) + ["--spacing"] + list(spacing) + ["--origin"] + list(origin)
    # NaN: refused in the converter's words, or replaced as with --nan zero, counted as the CLI counts them.
    bad = v.copy()
    bad[3, 4, 5, 1] = np.nan
    bad.tofile(raw_v)
    msg = cli_error("convert", raw_v, *geometry, "-o", ref)
    expect_error(lambda: pvcast.convert(bad, mine, spacing=spacing, origin=origin), msg)
    code, err = cli("convert", raw_v, *geometry, "--nan", "zero", "-o", ref, "-v", check=False, quiet=False)
    replaced = pvcast.convert(bad, mine, spacing=spacing, origin=origin, nan="zero")["non_finite"]
    assert code == 0 and ("replaced %d NaN/Inf values by 0" % replaced) in err, (replaced, err)


def expect_error(fn, message):
    try:
        fn()
    except pvcast.Error as e:
        assert str(e) == message, "message %r, expected %r" % (str(e), message)
        return
    raise AssertionError("no pvcast.Error for %r" % message)


def test_errors():
    assert issubclass(pvcast.Error, ValueError)
    d = workdir("py-errors")
    v, spacing, origin = pvcast.generate("moving-center", dims=(8, 8, 8))
    expect_error(lambda: pvcast.extract(np.zeros((4, 5), np.float32)), "v must be shaped (nz, ny, nx, 3); got (4, 5)")
    expect_error(lambda: pvcast.extract(np.zeros((4, 5, 6, 2))), "v must be shaped (nz, ny, nx, 3); got (4, 5, 6, 2)")
    expect_error(lambda: pvcast.render(v.astype(np.int64)), "v must hold float32 or float64 values; got int64")
    expect_error(lambda: pvcast.extract([1, 2, 3]), "v must be a NumPy array shaped (nz, ny, nx, 3); got list")
    expect_error(lambda: pvcast.extract(v, w=v[:4]), "w must be shaped like v (8, 8, 8, 3); got (4, 8, 8, 3)")
    expect_error(lambda: pvcast.extract(v, w="c"), "w must be 'a', 'b', 'liutex' or an array shaped like v; got 'c'")
    expect_error(lambda: pvcast.render(v, skip="all"), "skip: must be none, mask or hdda, got 'all'")
    expect_error(lambda: pvcast.render(v, backend="gpu"), "backend: must be auto, cpu or vulkan, got 'gpu'")
    expect_error(lambda: pvcast.render(v, color_by="speed"), "color_by: must be class or swirl, got 'speed'")
    expect_error(lambda: pvcast.render(v, colormap="jet"),
                 "colormap: must be ramp, viridis, magma, inferno, plasma or cividis, got 'jet'")
    expect_error(lambda: pvcast.render(v, color_range=(1, 0)), "color_range: must be two finite numbers LO < HI, got 1 0")
    expect_error(lambda: pvcast.render(v, show="saddles"),
                 "show: lists cores and/or bifurcations (or is none), got 'saddles'")
    expect_error(lambda: pvcast.render(v, camera="x.pvcc", fov=20),
                 "camera excludes fov")
    # NaN: the CLI's words, with the array's name where the CLI names its file.
    bad = v.copy()
    bad[1, 2, 3, 0] = np.inf
    bad[2, 2, 3, 2] = np.nan
    raw = os.path.join(d, "nan.raw")
    bad.tofile(raw)
    geometry = ["--dims", 8, 8, 8, "--spacing"] + list(spacing) + ["--origin"] + list(origin)
    msg = cli_error("extract", raw, *geometry, "-o", os.path.join(d, "x.vtk"))
    assert msg == "'%s' contains 2 NaN/Inf values; refusing (--nan-as-solid leaves their nodes out as no fluid)" % raw, msg
    expect_error(lambda: pvcast.extract(bad, spacing=spacing, origin=origin), msg.replace(raw, "v"))
    expect_error(lambda: pvcast.render(bad, spacing=spacing, origin=origin, backend="cpu"), msg.replace(raw, "v"))
    expect_error(lambda: pvcast.extract(v, spacing=(1, 0, 1)),
                 "spacing: must be three positive numbers of world units, got 0")
    # A broken container: the same message as the CLI's.
    pvb = os.path.join(d, "c.pvb")
    cli("convert", "moving-center", "--dims", 8, 8, 8, "-o", pvb)
    data = open(pvb, "rb").read()
    with open(pvb, "wb") as f:
        f.write(data[: len(data) // 2])
    msg = cli_error("render", pvb, "-o", os.path.join(d, "x.png"))
    expect_error(lambda: pvcast.open(pvb), msg)
    expect_error(lambda: pvcast.generate("nope"), cli_error("generate", "nope", "-o", os.path.join(d, "x.raw")))
    # The writers take what the CLI's -o takes (src/core/output_formats.h), and say so naming their argument.
    lines = pvcast.extract(v, spacing=spacing, origin=origin)
    for ext in ("vtk", "vtp"):
        lines.write_vtk(os.path.join(d, "l." + ext))
    assert open(os.path.join(d, "l.vtp"), "rb").read().startswith(b'<?xml version="1.0"?>\n<VTKFile type="PolyData"')
    obj = os.path.join(d, "l.obj")
    expect_error(lambda: lines.write_vtk(obj), "path '%s': extract writes a .vtk or .vtp file, not .obj" % obj)
    assert not os.path.exists(obj)
    jpg = os.path.join(d, "i.jpg")
    expect_error(lambda: pvcast.write_png(jpg, np.zeros((2, 2, 4), np.uint8)),
                 "path '%s': render writes a .png file, not .jpg" % jpg)
    expect_error(lambda: pvcast.convert(v, jpg, spacing=spacing, origin=origin),
                 "output '%s': convert writes a .pvb, .nrrd or .nhdr file, not .jpg" % jpg)


def test_series():
    d = workdir("py-series")
    # The tornado at three values of its time parameter, converted by the CLI as a series with w = Da.
    for k in range(3):
        cli("generate", "tornado", "--dims", 24, 24, 24, "--time", 20 * k, "-o", os.path.join(d, "t%d.nhdr" % k))
    idx = os.path.join(d, "t.pvb")
    cli("convert", os.path.join(d, "t*.nhdr"), "--series", "--dt", 20, "--w", "Da", "-o", idx)
    c = pvcast.open(idx)
    assert c.times == (0.0, 20.0, 40.0) and c.steps == 3, c.times
    assert "w: Da" in c.provenance
    # extract(time=): the step nearest to it, the CLI's lines.
    ref = os.path.join(d, "cli-19.vtk")
    cli("extract", idx, "--time", 19, "-o", ref)
    lines = pvcast.extract(c, time=19)
    assert Lines.from_module(lines).canonical() == read_vtk_lines(ref).canonical()
    assert lines.time is None and (lines.track_id == -1).all()
    # render(time=) and one Renderer over several steps give the CLI's pixels of each.
    frame = dict(width=64, height=48, backend="cpu")
    r = pvcast.Renderer(c, backend="cpu")
    for t in (40, 0, 20):
        png = os.path.join(d, "cli-%d.png" % t)
        cli("render", idx, "--time", t, "--width", 64, "--height", 48, "--backend", "cpu", "-o", png)
        want = pvcast.read_png(png)
        assert np.array_equal(pvcast.render(c, time=t, **frame), want), t
        assert np.array_equal(r.render(time=t, width=64, height=48), want), t
    assert r.times == (0.0, 20.0, 40.0)
    # A session opened at a time renders that step by default; a name works as the container does.
    assert np.array_equal(pvcast.Renderer(idx, time=20, backend="cpu").render(width=64, height=48),
                          pvcast.read_png(os.path.join(d, "cli-20.png")))
    # extract_all_times: one Lines per step with its time, tracks as `extract --all-times` writes them.
    steps = pvcast.extract_all_times(c)
    assert [s.time for s in steps] == [0.0, 20.0, 40.0]
    out = os.path.join(d, "all.vtk")
    cli("extract", idx, "--all-times", "-o", out)
    ids = {}  # the module's track id -> the CLI's: the same lines make the same tracks, whatever their numbers
    for k, s in enumerate(steps):
        mine = read_vtk_lines(os.path.join(d, "all-%05d.vtk" % k))
        assert Lines.from_module(s).canonical() == mine.canonical(), k
        assert (s.track_id >= 0).all() and len(set(s.track_id.tolist())) == len(s)
        theirs = mine.tracks()
        for line, t in Lines.from_module(s).tracks().items():
            assert ids.setdefault(t, theirs[line]) == theirs[line], (k, t)
    assert len(set(ids.values())) == len(ids)
    # Lines that continue keep their ids (the tornado's core does; many of its short pieces split or vanish).
    kept = len(set(steps[0].track_id.tolist()) & set(steps[1].track_id.tolist()))
    assert 0 < kept <= len(steps[1]), (kept, len(steps[1]))
    # Errors in the CLI's words.
    msg = cli_error("render", idx, "--time", 50, "-o", os.path.join(d, "x.png"))
    expect_error(lambda: pvcast.render(c, time=50, backend="cpu"), msg)
    expect_error(lambda: pvcast.extract(c, time=-5), cli_error("extract", idx, "--time", -5, "-o", os.path.join(d, "x.vtk")))
    v, spacing, origin = pvcast.generate("moving-center", dims=(8, 8, 8))
    expect_error(lambda: pvcast.extract(v, w="Da"),
                 "w = Da needs a time series (a series container): an array holds one time, so dv/dt is not known")



def expect_error_containing(fn, part, kind=None):
    try:
        fn()
    except (kind or pvcast.Error) as e:
        assert part in str(e), "message %r lacks %r" % (str(e), part)
        return str(e)
    raise AssertionError("no %s for %r" % ((kind or pvcast.Error).__name__, part))


def test_hostile():
    """Issue 25: axis sizes that wrapped, write_png's wrapped floats, camera FIFOs, outputs onto inputs, one
    Renderer in four threads, Ctrl-C inside a long call, and v scaled far beyond float32's comfortable range."""
    d = workdir("py-hostile")
    v, spacing, origin = pvcast.generate("stuart", dims=STUART_DIMS)
    # Axis sizes beyond an int: (2, 2, 2**32 + 2, 3) was extracted as 2 x 2 x 2; 2**31 + 4 was reported negative.
    for n in (2 ** 32 + 2, 2 ** 31 + 4):
        huge = np.broadcast_to(np.zeros(3, np.float32), (2, 2, n, 3))
        expect_error(lambda: pvcast.extract(huge),
                     "an array shaped (2, 2, %d, 3) has %d nodes along axis 2; a lattice holds at most 2147483647 per axis"
                     % (n, n))
        expect_error_containing(lambda: pvcast.convert(huge, os.path.join(d, "h.pvb")), "%d nodes along axis 2" % n)
    assert not os.path.exists(os.path.join(d, "h.pvb"))
    # write_png: floats are refused (300.7 became 44), integers outside 0..255 too; integers within are written.
    png = os.path.join(d, "x.png")
    img = np.full((4, 5, 4), 200, np.uint8)
    expect_error_containing(lambda: pvcast.write_png(png, img.astype(np.float64) + 100.7), "write_png needs uint8 values")
    expect_error(lambda: pvcast.write_png(png, img.astype(np.int32) + 100), "write_png needs values from 0 to 255; the image holds 300")
    expect_error(lambda: pvcast.write_png(png, img.astype(np.int16) - 201), "write_png needs values from 0 to 255; the image holds -1")
    assert not os.path.exists(png)
    pvcast.write_png(png, img.astype(np.int64))
    assert np.array_equal(pvcast.read_png(png), img)
    # A camera FIFO hung the render in open().
    fifo = os.path.join(d, "cam.pvcc")
    os.mkfifo(fifo)
    expect_error(lambda: pvcast.render(v, spacing=spacing, origin=origin, camera=fifo),
                 "cannot read camera file '%s': it is a FIFO, not a regular file" % fifo)
    expect_error(lambda: pvcast.read_png(fifo), "cannot open '%s': it is a FIFO, not a regular file" % fifo)
    # Outputs onto inputs: convert's output, write_vtk's path.
    nhdr = os.path.join(d, "g.nhdr")
    cli("generate", "moving-center", "--dims", 12, 12, 12, "-o", nhdr)
    header = open(nhdr, "rb").read()
    expect_error(lambda: pvcast.convert(nhdr, nhdr), "output '%s' is the input '%s'; refusing to overwrite an input" % (nhdr, nhdr))
    expect_error(lambda: pvcast.extract(nhdr).write_vtk(nhdr),
                 "write_vtk's path '%s' is the input '%s'; refusing to overwrite an input" % (nhdr, nhdr))
    pvb = os.path.join(d, "c.pvb")
    pvcast.convert(nhdr, pvb)
    container = open(pvb, "rb").read()
    expect_error_containing(lambda: pvcast.extract(pvcast.open(pvb)).write_vtk(pvb), "is the container")
    assert open(nhdr, "rb").read() == header and open(pvb, "rb").read() == container
    check_shared_renderer(v, spacing, origin)
    check_interrupt()
    check_scaling(v, spacing, origin)


def check_shared_renderer(v, spacing, origin):
    """One Renderer, frames asked from 4 threads at once: each equals the frame of a Renderer of its own."""
    from concurrent.futures import ThreadPoolExecutor
    frames = [dict(width=48 + 8 * i, height=40, min_swirl=0.05 * (i % 3), dvr=bool(i % 2)) for i in range(6)]
    alone = [pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", **f) for f in frames]
    shared = pvcast.Renderer(v, spacing=spacing, origin=origin, backend="cpu")
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda i: shared.render(**frames[i % len(frames)]), range(24)))
    wrong = sum(not np.array_equal(g, alone[i % len(frames)]) for i, g in enumerate(got))
    assert wrong == 0, "%d of %d frames from a shared Renderer differ" % (wrong, len(got))


def check_interrupt():
    """Ctrl-C inside a long render or extraction raises KeyboardInterrupt within a second or two, not at the end."""
    import signal
    # The extraction is interrupted after its first allocations (zeroing 166 MB takes a second on this loaded
    # machine, and no check runs inside a memset), in its derivation or face tests.
    for name, delay, call in (("render", 1.0, lambda: pvcast.render("tornado", dims=(64, 64, 64), backend="cpu",
                                                                    width=2048, height=2048, skip="none")),
                              ("extract", 2.0, lambda: pvcast.extract("abc", dims=(240, 240, 240)))):
        sent = [0.0]

        def interrupt():
            sent[0] = time.perf_counter()
            os.kill(os.getpid(), signal.SIGINT)

        timer = threading.Timer(delay, interrupt)
        timer.start()
        t0 = time.perf_counter()
        try:
            call()
            raise AssertionError("%s ran to its end (%.1f s) through the interrupt" % (name, time.perf_counter() - t0))
        except KeyboardInterrupt:
            late = time.perf_counter() - sent[0]
        timer.join()
        # Within a second on a quiet machine (docs/bad-input.md, 25.16); the bound leaves room for a machine shared
        # with a parallel build, where the threads that would poll wait for a core. The call itself runs far longer.
        assert sent[0] > 0 and late < 6.0, "%s: KeyboardInterrupt came %.2f s after the signal" % (name, late)
        # The module works on after an interrupt.
        assert len(pvcast.extract("moving-center", dims=(12, 12, 12))) == 1


def check_scaling(v, spacing, origin):
    """v -> c v for c from 1e-30 to 1e30: the same lines (exactly for powers of two), the same images."""
    ref = pvcast.extract(v, spacing=spacing, origin=origin)
    ref_img = pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", width=96, height=72, dvr=True)
    assert len(ref) == 3
    for c in (2.0 ** -60, 2.0 ** -50, 2.0 ** 50, 2.0 ** 100, 2.0 ** -100, 1e-30, 1e-15, 1e15, 1e30):
        cv = (v.astype(np.float64) * c).astype(np.float32)
        assert np.all(np.isfinite(cv))
        lines = pvcast.extract(cv, spacing=spacing, origin=origin)
        img = pvcast.render(cv, spacing=spacing, origin=origin, backend="cpu", width=96, height=72, dvr=True)
        exact = math.frexp(c)[0] == 0.5 and c > 2.0 ** -100  # at 2^-100 the smallest components fall below float's normal range
        if exact:
            assert np.array_equal(lines.points, ref.points) and np.array_equal(lines.offsets, ref.offsets), c
            assert np.array_equal(lines.swirl.astype(np.float64), ref.swirl.astype(np.float64) * c), c
            assert np.array_equal(img, ref_img), c
        else:
            assert len(lines) == len(ref) and abs(len(lines.points) - len(ref.points)) <= len(ref.points) // 100, c
            gap = max_voxel_distance(lines.points, spacing, STUART)
            assert gap < STUART_MAX_VOXELS, "c = %g: lines %.3g voxel from the exact ones" % (c, gap)
            # One level of difference is the context's default top (a quantile) moving with the rounding of the few
            # nodes near it; more than that in 1 pixel of 100 at most.
            off = np.abs(img.astype(np.int16) - ref_img.astype(np.int16)).max(axis=-1)
            differ = np.count_nonzero(off > 1)
            assert differ <= img.shape[0] * img.shape[1] // 100, "c = %g: %d pixels differ" % (c, differ)


def python_value(p):
    """A parameter's example (CLI words) as the keyword's Python value."""
    ex = p["example"]
    if p["type"] in ("vec3", "pair"):
        return tuple(float(x) for x in ex)
    if p["type"] == "dims":
        return tuple(int(x) for x in ex)
    if p["type"] == "int":
        return int(ex[0])
    if p["type"] == "float":
        return float(ex[0])
    return ex[0]


def test_keywords():
    """Every keyword of the table is taken by the functions of its commands and means what the CLI's flag means:
    each one alone, set to its example, gives the CLI's lines (extract) and pixels (render) with that flag."""
    d = workdir("py-keywords")
    params = pvcast.parameters()
    seen = {"extract": 0, "render": 0, "convert": 0}
    for p in params:
        # time_series needs frames and observer a series of snapshots (test_observer takes it on one).
        if not p["example"] or p["name"] in ("time_series", "observer"):
            continue
        kw = {p["name"]: python_value(p)}
        geometry = {} if p["name"] == "dims" else {"dims": (12, 12, 12)}
        base = ["moving-center"] + ([] if p["name"] == "dims" else ["--dims", 12, 12, 12])
        if "extract" in p["commands"]:
            ref = os.path.join(d, p["name"] + ".vtk")
            cli("extract", *base, p["flag"], *p["example"], "-o", ref)
            got = Lines.from_module(pvcast.extract("moving-center", **geometry, **kw))
            assert got.canonical() == read_vtk_lines(ref).canonical(), p["name"]
            seen["extract"] += 1
        if "render" in p["commands"] and p["name"] not in ("device",):
            ref = os.path.join(d, p["name"] + ".png")
            # Small frames on the CPU backend, but for the keyword under test.
            frame = {k: x for k, x in (("backend", "cpu"), ("width", 64), ("height", 48)) if k != p["name"]}
            flags = [w for k, x in frame.items() for w in ("--" + k, x)]
            cli("render", *base, *flags, p["flag"], *p["example"], "-o", ref)
            img = pvcast.render("moving-center", **geometry, **frame, **kw)
            assert np.array_equal(img, pvcast.read_png(ref)), p["name"]
            seen["render"] += 1
        if "convert" in p["commands"]:
            pvcast.convert("moving-center", os.path.join(d, p["name"] + ".pvb"), **geometry, **kw)
            seen["convert"] += 1
    assert seen["extract"] >= 8 and seen["render"] >= 35 and seen["convert"] >= 6, seen
    # Frame keywords go to Renderer.render, the others to Renderer(): each refuses the other's by name.
    r = pvcast.Renderer("moving-center", dims=(12, 12, 12), backend="cpu")
    try:
        r.render(backend="cpu")
        raise AssertionError("Renderer.render took backend")
    except TypeError as e:
        assert "unexpected keyword argument 'backend'" in str(e) and "min_swirl" in str(e), str(e)
    try:
        pvcast.Renderer("moving-center", width=10)
        raise AssertionError("Renderer took width")
    except TypeError as e:
        assert "'width'" in str(e), str(e)
    try:
        pvcast.extract("moving-center", min_strenght=0.1)
        raise AssertionError("a misspelt keyword was taken")
    except TypeError as e:
        assert "min_strength" in str(e) and len(str(e)) < 2000, str(e)
    expect_error(lambda: pvcast.extract("moving-center", min_strength=-1), "min_strength: must be a number >= 0, got -1")
    expect_error(lambda: pvcast.render("moving-center", camera_position=(0, float("nan"), 0)),
                 "camera_position: must be three finite numbers of world units, got nan")
    expect_error(lambda: pvcast.render("moving-center", width=2.5), "width: must be an integer from 1 to 16384 pixels, "
                 "got 2.5 (float)")
    v, spacing, origin = pvcast.generate("moving-center", dims=(8, 8, 8))
    expect_error(lambda: pvcast.extract(v, dims=(8, 8, 8)), "dims applies to a data set or file name, not to an array")
    # The docstrings list every keyword.
    for name in ("min_strength", "min_swirl", "tolerance"):
        assert name in pvcast.extract.__doc__, name
    for p in params:
        if "render" in p["commands"]:
            assert p["name"] in pvcast.render.__doc__, p["name"]


def test_solids():
    """mask_array (an array, or a file's name) and nan_as_solid leave nodes out as the CLI's flags do; outline,
    legend and axes draw what render's flags draw."""
    d = workdir("py-solids")
    v, spacing, origin = pvcast.generate("moving-center", dims=(24, 24, 24))
    nz, ny, nx = v.shape[:3]
    z, y, x = np.meshgrid(*[origin[a] + spacing[a] * np.arange(n) for a, n in ((2, nz), (1, ny), (0, nx))], indexing="ij")
    ball = (x - 0.5) ** 2 + (y - 0.5) ** 2 + (z - 2.0) ** 2 < 0.6 ** 2
    masked = pvcast.extract(v, spacing=spacing, origin=origin, mask_array=~ball)
    assert len(masked) >= 2 and np.all(np.linalg.norm(masked.points - [0.5, 0.5, 2.0], axis=1) > 0.58), masked
    w = v.copy()
    w[ball] = np.nan
    try:
        pvcast.extract(w, spacing=spacing, origin=origin)
        raise AssertionError("NaN did not refuse the array")
    except pvcast.Error as e:
        assert "--nan-as-solid" in str(e), e
    marked = pvcast.extract(w, spacing=spacing, origin=origin, nan_as_solid=True)
    assert np.array_equal(marked.points, masked.points)
    # The CLI on the same field, with the mask as a NRRD file beside it... as a raw file: the same lines.
    raw, mraw = os.path.join(d, "v.raw"), os.path.join(d, "fluid.raw")
    v.astype(np.float32).tofile(raw)
    (~ball).astype(np.float32).tofile(mraw)
    geometry = ["--dims", "24", "24", "24", "--spacing"] + ["%.17g" % s for s in spacing] + ["--origin"] + \
        ["%.17g" % o for o in origin]
    check_lines_equal_cli(pvcast.extract(raw, dims=(24, 24, 24), spacing=spacing, origin=origin, mask_array=mraw),
                          [raw] + geometry + ["--mask-array", mraw], d, "mask")
    plain = pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", width=96, height=72)
    annotated = pvcast.render(v, spacing=spacing, origin=origin, backend="cpu", width=96, height=72, outline=True,
                              legend=True, axes=True)
    assert annotated.shape == plain.shape and np.any(annotated != plain)
    png = os.path.join(d, "a.png")
    cli("render", raw, *geometry, "--width", "96", "--height", "72", "--backend", "cpu", "--outline", "--legend",
        "--axes", "-o", png)
    assert np.array_equal(pvcast.read_png(png), pvcast.render(raw, dims=(24, 24, 24), spacing=spacing, origin=origin,
                                                              backend="cpu", width=96, height=72, outline=True,
                                                              legend=True, axes=True))


def test_agree():
    """extract gives the CLI's lines by every door (array, name, container by name and opened), under every
    strength criterion, with the CLI's per-line figures, summary, note and refusals."""
    import warnings
    d = workdir("py-agree")
    dims = (32, 32, 32)
    v, spacing, origin = pvcast.generate("borromean", dims=dims)
    pvb = os.path.join(d, "b.pvb")
    cli("convert", "borromean", "--dims", *dims, "-o", pvb)
    counts = {}
    for strength in (None, 0.0, 0.3):
        flag = [] if strength is None else ["--min-strength", strength]
        kw = {} if strength is None else {"min_strength": strength}
        dense = pvcast.extract(v, spacing=spacing, origin=origin, **kw)
        check_lines_equal_cli(dense, ["borromean", "--dims", *dims, *flag], d, "dense-%s" % strength)
        check_lines_equal_cli(pvcast.extract("borromean", dims=dims, **kw), ["borromean", "--dims", *dims, *flag], d,
                              "name-%s" % strength)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            for lines in (pvcast.extract(pvb, **kw), pvcast.extract(pvcast.open(pvb), **kw)):
                check_lines_equal_cli(lines, [pvb, *flag], d, "container-%s" % strength)
        notes = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
        if strength == 0.0:  # below the container's 0.1, by both doors
            assert notes == ["--min-strength 0 is below the container's 0.1; its mask holds no weaker lines"] * 2, notes
        else:
            assert notes == [], notes
        counts[strength] = len(dense)
    # The criterion is what removes the weak lines: the default keeps far fewer than 0, and 0.3 fewer still.
    assert counts[0.0] > 2 * counts[None] > 2 * counts[0.3] > 0, counts

    # Per line: id, closed, length and coreline share, as the points say; the repr counts isolated points apart.
    lines = pvcast.extract(v, spacing=spacing, origin=origin, min_strength=0.0)
    o, p, cls = lines.offsets, lines.points, lines.line_class
    assert list(lines.line_id) == list(range(len(lines)))
    singles = 0
    for i in range(len(lines)):
        pts = p[o[i]:o[i + 1]]
        ring = np.vstack([pts, pts[:1]]) if lines.closed[i] else pts
        seg = np.linalg.norm(np.diff(ring, axis=0), axis=1)
        assert abs(lines.length[i] - seg.sum()) <= 1e-12 * max(1.0, seg.sum())
        c = np.append(cls[o[i]:o[i + 1]], cls[o[i]])[:len(ring)] == 1
        share = (0.5 * seg * (c[:-1].astype(float) + c[1:])).sum() / seg.sum() if seg.sum() > 0 else float(c[0])
        assert abs(lines.coreline_share[i] - share) < 1e-12, (i, lines.coreline_share[i], share)
        singles += o[i + 1] - o[i] == 1
    assert singles > 0
    polys = len(lines) - singles
    assert repr(lines).startswith("<pvcast.Lines: %d lines (" % polys), repr(lines)
    assert (" and %d isolated points, %d points>" % (singles, len(p))) in repr(lines), repr(lines)

    # What the CLI refuses, in its words.
    msg = cli_error("extract", "borromean", "--dims", *dims, "--tolerance", 5e-8, "-o", os.path.join(d, "x.vtk"))
    expect_error(lambda: pvcast.extract(v, spacing=spacing, origin=origin, tolerance=5e-8), msg)
    expect_error(lambda: pvcast.extract(pvcast.open(pvb), tolerance=5e-8), msg)
    expect_error(lambda: pvcast.extract(v, spacing=(1, 1, 1e300)),
                 "'v': spacing along axis 2 is 1e+300; pvcast computes in float32, so it must lie between 1e-30 and 1e30")


def test_vtk():
    """Lines.to_vtk: ParaView's VTK polydata with the arrays PVLines outputs (skipped without `import vtk`)."""
    try:
        from vtkmodules.util import numpy_support as ns
    except ImportError:
        skip("/usr/bin/python3 cannot import vtk (apt-get install python3-paraview)")
    v, spacing, origin = pvcast.generate("borromean", dims=(24, 24, 24))
    lines = pvcast.extract(v, spacing=spacing, origin=origin, min_strength=0.0)
    pd = lines.to_vtk()
    assert pd.GetClassName() == "vtkPolyData"
    o = lines.offsets
    count = np.diff(o)
    assert pd.GetNumberOfVerts() == int((count == 1).sum()) > 0 and pd.GetNumberOfLines() == int((count > 1).sum())
    assert np.array_equal(ns.vtk_to_numpy(pd.GetPoints().GetData()), lines.points)
    for name, values in (("class", lines.line_class), ("swirling_strength", lines.swirl), ("residual", lines.residual)):
        assert np.array_equal(ns.vtk_to_numpy(pd.GetPointData().GetArray(name)), values), name
    assert pd.GetPointData().GetScalars().GetName() == "class"
    # Cells: vertices first, then polylines (a closed one repeating its first point), each with its line's figures.
    order = np.concatenate([np.flatnonzero(count == 1), np.flatnonzero(count > 1)])
    cd = pd.GetCellData()
    assert np.array_equal(ns.vtk_to_numpy(cd.GetArray("line_id")), order)
    assert np.array_equal(ns.vtk_to_numpy(cd.GetArray("closed")), lines.closed[order].astype(np.uint8))
    assert np.array_equal(ns.vtk_to_numpy(cd.GetArray("length")), lines.length[order])
    assert np.array_equal(ns.vtk_to_numpy(cd.GetArray("coreline_share")), lines.coreline_share[order])
    from vtkmodules.vtkCommonCore import vtkIdList
    ids = vtkIdList()
    for c in range(pd.GetNumberOfCells()):
        pd.GetCellPoints(c, ids)
        i = order[c]
        want = list(range(o[i], o[i + 1])) + ([o[i]] if lines.closed[i] else [])
        assert [ids.GetId(k) for k in range(ids.GetNumberOfIds())] == want, c


def test_observer():
    d = workdir("py-observer")
    # The tornado at three values of its time parameter as series snapshots: the optimal observer's cores through the
    # keywords observer and observer_radius are the CLI's lines and pixels, and not the plain ones.
    for k in range(3):
        cli("generate", "tornado", "--dims", 20, 20, 20, "--time", 2 * k, "-o", os.path.join(d, "t%d.nhdr" % k))
    glob = os.path.join(d, "t*.nhdr")
    args = [glob, "--series", "--dt", 2, "--time", 2, "--observer", "optimal", "--observer-radius", 3]
    kw = dict(series=True, dt=2, time=2, observer="optimal", observer_radius=3)
    lines = pvcast.extract(glob, **kw)
    check_lines_equal_cli(lines, args, d, "observer")
    plain = pvcast.extract(glob, series=True, dt=2, time=2)
    assert Lines.from_module(plain).canonical() != Lines.from_module(lines).canonical()
    png = os.path.join(d, "cli.png")
    cli("render", *args, "--width", 64, "--height", 48, "--backend", "cpu", "-o", png)
    assert np.array_equal(pvcast.render(glob, width=64, height=48, backend="cpu", **kw), pvcast.read_png(png))
    # w = "liutex" on an array is the CLI's on the data set.
    v, spacing, origin = pvcast.generate("burgers", dims=(32, 32, 32))
    liutex = pvcast.extract(v, spacing=spacing, origin=origin, w="liutex", min_strength=0)
    assert len(liutex) == 1  # the axis
    check_lines_equal_cli(liutex, ["burgers", "--dims", 32, 32, 32, "--w", "liutex", "--min-strength", 0], d, "liutex")
    # Errors in the CLI's words; an array holds one time, so it has no observer.
    single = os.path.join(d, "t0.nhdr")
    msg = cli_error("extract", single, "--observer", "optimal", "-o", os.path.join(d, "x.vtk"))
    expect_error(lambda: pvcast.extract(single, observer="optimal"), msg)
    expect_error(lambda: pvcast.extract(v, observer="optimal"), "observer applies to a data set or file name, not to an array")


TESTS = {"keywords": test_keywords, "lines": test_lines, "images": test_images, "gil": test_gil, "convert": test_convert,
         "errors": test_errors, "agree": test_agree, "vtk": test_vtk, "hostile": test_hostile,
         "series": test_series, "solids": test_solids, "observer": test_observer}

if __name__ == "__main__":
    names = sys.argv[1:] or list(TESTS)
    for n in names:
        t0 = time.perf_counter()
        TESTS[n]()
        print("ok %s (%.1f s)" % (n, time.perf_counter() - t0))
