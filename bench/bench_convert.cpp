// Converter benchmark: raw float32 inputs on disk converted to .pvb; throughput, peak RSS and time split as JSON.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "converter/volume_reader.h"
#include "core/atomic_file.h"
#include "container/pvb_file.h"
#include "bench_options.h"
#include "machine_info.h"

namespace {

// Writes the data set as raw float32 slice by slice, so even 1024^3 (12.9 GB) never sits in memory.
void writeRawInput(const std::string& name, int n, const std::string& path) {
    auto gen = pv::openGenerator(name, {n, n, n}, 0.0);
    pv::AtomicFile out(path);
    std::vector<float> slab(std::size_t(n) * n * 3 * 8);
    for (int k = 0; k < n; k += 8) {
        int k1 = std::min(n, k + 8);
        gen->readSlices(k, k1, slab.data());
        out.write(slab.data(), std::size_t(k1 - k) * n * n * 3 * sizeof(float));
    }
    out.commit();
}

// The 1-minute load average before a run: on a shared machine it says how far the figures are from idle ones.
double loadAverage() {
    double l = -1;
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
        if (std::fscanf(f, "%lf", &l) != 1) l = -1;
        std::fclose(f);
    }
    return l;
}

// Writes the input in a child process too: a parent whose TBB workers once ran would fork a converter without
// them (a forked child inherits a scheduler that believes its workers exist), which then ran on one core.
void writeRawInputInChild(const std::string& name, int n, const std::string& path) {
    pid_t pid = fork();
    if (pid == 0) {
        try {
            writeRawInput(name, n, path);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "pvcast-bench-convert: error: %s\n", e.what());
            _exit(1);
        }
        _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("writing " + path + " failed");
}

// Converts in a child process so getrusage reports this conversion's own peak RSS.
pvbench::Json convertOnce(const std::string& raw, int n, const std::string& pvb) {
    const double load = loadAverage();
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        pv::ReaderOptions ro;
        ro.dims = {n, n, n};
        ro.haveDims = true;
        ro.spacing = {1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1)};
        pv::ConvertOptions o;
        pv::ConvertStats st = pv::convertToPvb([&] { return pv::openVolume(raw, ro); }, pvb, o);
        pv::PvbFile f(pvb);
        struct rusage ru {};
        getrusage(RUSAGE_SELF, &ru);
        using pvbench::num;
        const double inputMB = double(n) * n * n * 12 / 1e6;
        pvbench::Json r;
        r["dims"] = n;
        r["input_mb"] = num(inputMB, "%.1f");
        r["seconds"] = num(st.totalSeconds, "%.3f");
        r["input_mb_per_s"] = num(inputMB / st.totalSeconds, "%.1f");
        r["peak_rss_mb"] = num(ru.ru_maxrss / 1024.0, "%.1f");
        // CPU over wall time: how many of the cores the conversion kept busy.
        const double cpu = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
        r["cpu_s"] = num(cpu, "%.3f");
        r["read_s"] = num(st.readSeconds, "%.3f");
        r["derive_s"] = num(st.deriveSeconds, "%.3f");
        r["mask_s"] = num(st.maskSeconds, "%.3f");
        r["compress_s"] = num(st.compressSeconds, "%.3f");
        r["bricks"] = st.leaves;
        r["active_leaves"] = st.activeLeaves;
        r["active_leaf_fraction"] = num(double(st.activeLeaves) / double(st.totalLeaves), "%.5f");
        r["active_cell_fraction"] = num(st.activeFraction, "%.5f");
        r["compression_ratio"] = num(double(f.header().rawBrickBytes) / double(f.compressedBytes()), "%.3f");
        r["pvb_mb"] = num(f.fileBytes() / 1e6, "%.1f");
        r["load_avg_before"] = num(load, "%.2f");
        const std::string text = pv::jsonText(r);
        if (write(fds[1], text.data(), text.size()) != ssize_t(text.size())) _exit(2);
        _exit(0);
    }
    close(fds[1]);
    std::string out;
    char buf[512];
    ssize_t r;
    while ((r = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, std::size_t(r));
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("conversion of " + raw + " failed");
    return pvbench::Json::parse(out);
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::ConvertBenchOptions o;
    if (int rc = 0; !pvbench::commandLine(argc, argv, o, rc)) return rc;
    try {
        const std::string& name = o.dataset;
        const std::string& dir = o.dir;
        const std::vector<int>& sizes = o.sizes;
        pvbench::StreamedObject out;
        out.member("benchmark", "convert");
        out.member("machine", pvbench::machineJson());
        out.member("dataset", name);
        out.member("w", "a");
        out.member("input", "raw float32");
        out.beginArray("results");
        for (std::size_t i = 0; i < sizes.size(); ++i) {
            std::string raw = dir + "/pvcast-bench-" + name + "-" + std::to_string(sizes[i]) + ".f32";
            std::string pvb = dir + "/pvcast-bench-" + name + "-" + std::to_string(sizes[i]) + ".pvb";
            writeRawInputInChild(name, sizes[i], raw);
            // Drop nothing from the page cache: the figure is for a warm input, stated in the README.
            out.element(convertOnce(raw, sizes[i], pvb));
            std::filesystem::remove(raw);
            std::filesystem::remove(pvb);
        }
        out.endArray();
        out.finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-convert: error: %s\n", e.what());
        return 1;
    }
}
