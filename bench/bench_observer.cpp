// The optimal observer's cost per node against its radius R (core/observer.h): box sums keep it flat in R, where a
// direct sum over the (2R + 1)^3 neighbourhood would grow as R^3. Also the Liutex pair per node, for scale. The
// field is the tests' steady vortex seen by a turning, drifting observer (tests/observer_fields.h); --write-series
// writes its snapshots (NRRD, --dt apart), the README's example of objective cores.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "../tests/observer_fields.h"
#include "bench_json.h"
#include "converter/field_io.h"
#include "core/liutex.h"
#include "core/observer.h"
#include "machine_info.h"

int main(int argc, char** argv) {
    CLI::App app{"pvcast-bench-observer: seconds per node of --observer optimal against R, and of --w liutex"};
    int n = 64, repeat = 3;
    std::vector<int> radii{1, 2, 4, 8, 16};
    std::string seriesDir;
    int steps = 5;
    double dt = 0.05;
    app.add_option("--dims", n, "nodes per axis of the field (n^3)")->capture_default_str();
    app.add_option("--write-series", seriesDir, "write STEPS snapshots DIR/turning-K.nhdr, DT apart, and exit");
    app.add_option("--steps", steps, "--write-series: snapshots")->capture_default_str();
    app.add_option("--dt", dt, "--write-series: time between them")->capture_default_str();
    app.add_option("--radii", radii, "observer radii in voxels")->capture_default_str();
    app.add_option("--repeat", repeat, "runs per radius (the median is kept)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    try {
        const pvtest::TurningVortex f;
        const pv::Dims d{n, n, n};
        if (!seriesDir.empty()) {
            std::filesystem::create_directories(seriesDir);
            for (int k = 0; k < steps; ++k) pv::writeNrrd(seriesDir + "/turning-" + std::to_string(k) + ".nhdr", f.sample(k * dt, d));
            std::fprintf(stderr, "wrote %d snapshots of %d^3 to %s, t = 0 .. %g\n", steps, n, seriesDir.c_str(), (steps - 1) * dt);
            return 0;
        }
        const pv::Grid v = f.sample(0.5, d), vt = f.sampleRate(0.5, d);
        const double nodes = double(v.lattice.nodeCount());

        pvbench::StreamedObject out;
        out.member("benchmark", "observer");
        out.member("machine", pvbench::machineJson());
        out.member("dims", pvbench::dims3(d));
        out.beginArray("observer");
        for (int r : radii) {
            const double s = pvbench::medianSeconds(repeat, [&] { (void)pv::observeOptimal(v, vt, r); });
            pvbench::Json row;
            row["radius"] = r;
            row["seconds"] = pvbench::num(s, "%.4g");
            row["ns_per_node"] = pvbench::num(s / nodes * 1e9, "%.4g");
            out.element(row);
            std::fprintf(stderr, "R = %2d: %.3f s, %.0f ns per node\n", r, s, s / nodes * 1e9);
        }
        out.endArray();
        const double lt = pvbench::medianSeconds(repeat, [&] { (void)pv::liutexPair(v); });
        out.member("liutex_ns_per_node", pvbench::num(lt / nodes * 1e9, "%.4g"));
        std::fprintf(stderr, "liutex: %.3f s, %.0f ns per node\n", lt, lt / nodes * 1e9);
        out.finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-observer: %s\n", e.what());
        return 1;
    }
    return 0;
}
