"""Helpers the Python-module and ParaView tests share: the CLI, its .vtk lines, exact lines and canonical forms.

Runs under Debian's /usr/bin/python3 (numpy). Lines are compared as the CLI writes them: points in float32.
"""
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

SKIP = 77  # ctest's SKIP_RETURN_CODE for these tests

CLI = os.environ.get("PVCAST_CLI", "")


def skip(why):
    print("SKIP: " + why)
    sys.exit(SKIP)


def paraview_or_skip():
    """pvbatch and the built plugin, or the test reports skipped: returns (pvbatch path, plugin path)."""
    import shutil
    pvbatch = shutil.which("pvbatch")
    if not pvbatch:
        skip("pvbatch is not installed (apt-get install paraview)")
    plugin = os.environ.get("PVCAST_PLUGIN", "")
    if not plugin or not os.path.exists(plugin):
        skip("the ParaView plugin was not built (no ParaView CMake package at configure time): '%s'" % plugin)
    return pvbatch, plugin


def cli(*args, check=True, quiet=True):
    """Runs the pvcast CLI (with -q unless told otherwise); returns (exit code, stderr)."""
    if not CLI or not os.path.exists(CLI):
        raise RuntimeError("PVCAST_CLI does not name the pvcast executable: '%s'" % CLI)
    p = subprocess.run([CLI] + [str(a) for a in args] + (["-q"] if quiet else []), capture_output=True, text=True)
    if check and p.returncode != 0:
        raise RuntimeError("pvcast %s failed: %s" % (" ".join(map(str, args)), p.stderr))
    return p.returncode, p.stderr


def cli_error(*args):
    """The message the CLI prints after 'pvcast: error: ' for a command that must fail."""
    code, err = cli(*args, check=False)
    assert code != 0, "pvcast %s should have failed" % (args,)
    line = err.strip().splitlines()[-1]
    assert line.startswith("pvcast: error: "), line
    return line[len("pvcast: error: "):]


class Lines:
    """Polylines as lists of point indices into float32 points, with per-point class, swirl and residual."""

    def __init__(self, points, cells, closed, cls, swirl, residual, track=None):
        self.points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
        self.track = None if track is None else np.asarray(track, dtype=np.int64)  # per point: its line's track id
        self.cells = [list(c) for c in cells]
        self.closed = list(closed)
        self.cls = np.asarray(cls, dtype=np.int32)
        self.swirl = np.asarray(swirl, dtype=np.float32)
        self.residual = np.asarray(residual, dtype=np.float32)

    @staticmethod
    def from_module(l):
        """From a pvcast.Lines."""
        o = l.offsets
        cells = [list(range(o[i], o[i + 1])) for i in range(len(o) - 1)]
        track = np.repeat(l.track_id, np.diff(o)) if (l.track_id >= 0).any() else None
        return Lines(l.points, cells, l.closed, l.line_class, l.swirl, l.residual, track)

    def canonical(self):
        """Each line as a tuple of (point, class, swirl, residual), in one direction and, for a loop, from its
        smallest point; sorted: equal line sets compare equal whatever the order pieces came in."""
        out = []
        for c, closed in zip(self.cells, self.closed):
            s = [(tuple(self.points[i].tolist()), int(self.cls[i]), float(self.swirl[i]), float(self.residual[i]))
                 for i in c]
            if closed:
                k = s.index(min(s))
                s = s[k:] + s[:k]
                r = [s[0]] + s[1:][::-1]
            else:
                r = s[::-1]
            out.append((closed, tuple(min(s, r))))
        return sorted(out)

    def tracks(self):
        """The track id of each line, keyed by the line's canonical form (a time series' lines carry ids)."""
        keys = [k for k in self.canonical()]
        ids = {}
        for c, closed in zip(self.cells, self.closed):
            one = Lines(self.points, [c], [closed], self.cls, self.swirl, self.residual).canonical()[0]
            ids[one] = int(self.track[c[0]])
        assert len(ids) == len(keys)
        return ids

    def segments(self):
        """Unordered point pairs of every segment (a loop's closing one too) and lone points, as a sorted list."""
        segs = []
        for c, closed in zip(self.cells, self.closed):
            pts = [tuple(self.points[i].tolist()) for i in c]
            if len(pts) == 1:
                segs.append((pts[0], pts[0]))
            n = len(pts) if closed else len(pts) - 1
            for i in range(n if len(pts) > 1 else 0):
                a, b = pts[i], pts[(i + 1) % len(pts)]
                segs.append((min(a, b), max(a, b)))
        return sorted(segs)

    def joined(self):
        """Pieces that end at the same point joined into lines (loops closed), as the distributed outputs need."""
        pieces = [list(c) for c in self.cells]
        key = lambda i: tuple(self.points[i].tolist())
        ends = {}
        for p, (c, closed) in enumerate(zip(pieces, self.closed)):
            if not closed and len(c) >= 2:
                ends.setdefault(key(c[0]), []).append((p, 0))
                ends.setdefault(key(c[-1]), []).append((p, 1))
        used = [False] * len(pieces)
        cells, closedOut = [], []

        def partner(p, e):
            for q in ends.get(key(pieces[p][0] if e == 0 else pieces[p][-1]), []):
                if q != (p, e):
                    return q
            return None

        for s in range(len(pieces)):
            if used[s]:
                continue
            if self.closed[s] or len(pieces[s]) < 2:
                used[s] = True
                cells.append(pieces[s])
                closedOut.append(self.closed[s])
                continue
            first, fe = s, 0
            while True:
                q = partner(first, fe)
                if q is None or used[q[0]]:
                    break
                if q[0] == s:
                    first, fe = s, 0
                    break
                first, fe = q[0], 1 - q[1]
            line, cur, start, closed = [], first, fe, False
            while True:
                used[cur] = True
                run = pieces[cur] if start == 0 else pieces[cur][::-1]
                line += run if not line else run[1:]
                q = partner(cur, 1 - start)
                if q is None:
                    break
                if used[q[0]]:
                    if q[0] == first and len(line) > 2:
                        closed = True
                        line.pop()
                    break
                cur, start = q
            cells.append(line)
            closedOut.append(closed)
        return Lines(self.points, cells, closedOut, self.cls, self.swirl, self.residual)


def read_vtk_lines(path):
    """The CLI's legacy VTK polydata (pvcast extract -o): POINTS, VERTICES, LINES and the three point arrays."""
    with open(path) as f:
        tok = f.read().split()
    i, points, cells, closed, data = 0, [], [], [], {}
    while i < len(tok):
        t = tok[i]
        if t == "POINTS":
            n = int(tok[i + 1])
            points = [float(x) for x in tok[i + 3:i + 3 + 3 * n]]
            i += 3 + 3 * n
        elif t in ("LINES", "VERTICES"):
            n = int(tok[i + 1])
            i += 3
            for _ in range(n):
                k = int(tok[i])
                idx = [int(x) for x in tok[i + 1:i + 1 + k]]
                i += 1 + k
                loop = len(idx) > 2 and idx[0] == idx[-1]
                cells.append(idx[:-1] if loop else idx)
                closed.append(loop)
        elif t == "SCALARS":
            name = tok[i + 1]
            n = len(points) // 3
            data[name] = [float(x) for x in tok[i + 6:i + 6 + n]]  # SCALARS name type 1 LOOKUP_TABLE default
            i += 6 + n
        else:
            i += 1
    return Lines(points, cells, closed, data.get("class", []), data.get("swirling_strength", []),
                 data.get("residual", []), data.get("track_id"))


# The exact PV lines (DESIGN.md section 3), as point + direction in world coordinates.
STUART = [((0.0, 0.0, 0.0), (1.0, 0.0, 1.0)), ((-2 * math.pi, 0.0, 0.0), (1.0, 0.0, 1.0)),
          ((-math.pi, 0.0, 0.0), (1.0, 0.0, 1.0))]
MOVING_CENTER = [((1.5, -0.5, 0.0), (-0.5, 0.5, 1.0))]
# How far the small Stuart lattices' points may lie from the exact lines, in voxels: their worst point sits in the
# lattice's corner cells, where the one-sided differences and the cubic reconstruction's extrapolated border nodes
# put it 0.0102 voxel off at 40 x 24 x 36 (trilinear: 0.0091; the median point 0.0035); tests/test_util.h has it too.
STUART_MAX_VOXELS = 0.0125


def max_voxel_distance(points, spacing, exact):
    """The largest distance, in voxels, from any point to its nearest exact line."""
    s = np.asarray(spacing, dtype=np.float64)
    p = np.asarray(points, dtype=np.float64) / s
    best = np.full(len(p), np.inf)
    for a, d in exact:
        a = np.asarray(a) / s
        d = np.asarray(d) / s
        d = d / np.linalg.norm(d)
        q = p - a
        best = np.minimum(best, np.linalg.norm(q - np.outer(q @ d, d), axis=1))
    return float(best.max()) if len(best) else 0.0


def moving_center_acceleration(dims, spacing, origin):
    """a = Jv of the moving center, exactly: (-x - t/2 + 3/2, -y + t/2 - 1/2, 0), as an (nz, ny, nx, 3) float32 array."""
    nx, ny, nz = dims
    z, y, x = np.meshgrid(origin[2] + spacing[2] * np.arange(nz), origin[1] + spacing[1] * np.arange(ny),
                          origin[0] + spacing[0] * np.arange(nx), indexing="ij")
    return np.stack([-x - z / 2 + 1.5, -y + z / 2 - 0.5, np.zeros_like(x)], axis=-1).astype(np.float32)


def workdir(name):
    return tempfile.mkdtemp(prefix="pvcast-%s-" % name)
