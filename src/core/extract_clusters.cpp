// Union-find over the candidates in hash buckets as wide as the largest merge distance.
#include "core/extract_clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace pv {
namespace extract {

namespace {

// Union-find over candidates: clusters of one root each.
struct DisjointSets {
    std::vector<int> parent;
    explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(int a, int b) {
        a = find(a); b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

struct BucketKey {
    std::int64_t x, y, z;
    bool operator==(const BucketKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct BucketHash {
    std::size_t operator()(const BucketKey& k) const {
        std::uint64_t h = std::uint64_t(k.x) * 0x9E3779B97F4A7C15ull;
        h ^= std::uint64_t(k.y) * 0xC2B2AE3D27D4EB4Full + (h >> 29);
        h ^= std::uint64_t(k.z) * 0x165667B19E3779F9ull + (h >> 31);
        return std::size_t(h);
    }
};

}  // namespace

std::vector<int> mergeCandidates(const std::vector<Candidate>& cands, int& clusterCount) {
    DisjointSets ds(cands.size());
    // Buckets as wide as the largest merge distance, so every merge partner is in a neighbouring bucket.
    double bucket = 2 * kMergeMin;
    for (const Candidate& c : cands) bucket = std::max(bucket, 2 * c.radius);
    std::unordered_map<BucketKey, std::vector<int>, BucketHash> buckets;
    auto keyOf = [bucket](const std::array<double, 3>& p) {
        return BucketKey{std::int64_t(std::floor(p[0] / bucket)), std::int64_t(std::floor(p[1] / bucket)),
                         std::int64_t(std::floor(p[2] / bucket))};
    };
    for (std::size_t i = 0; i < cands.size(); ++i) buckets[keyOf(cands[i].p)].push_back(int(i));
    for (std::size_t i = 0; i < cands.size(); ++i) {
        BucketKey k = keyOf(cands[i].p);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = buckets.find({k.x + dx, k.y + dy, k.z + dz});
                    if (it == buckets.end()) continue;
                    for (int j : it->second) {
                        if (j <= int(i)) continue;
                        double d2 = 0;
                        for (int a = 0; a < 3; ++a) d2 += (cands[i].p[a] - cands[j].p[a]) * (cands[i].p[a] - cands[j].p[a]);
                        double r = cands[i].radius + cands[j].radius;
                        if (d2 <= r * r) ds.unite(int(i), j);
                    }
                }
    }
    std::vector<int> cluster(cands.size(), -1), rootCluster(cands.size(), -1);
    clusterCount = 0;
    for (std::size_t i = 0; i < cands.size(); ++i) {
        int r = ds.find(int(i));
        if (rootCluster[r] < 0) rootCluster[r] = clusterCount++;
        cluster[i] = rootCluster[r];
    }
    return cluster;
}

}  // namespace extract
}  // namespace pv
