// Clustering of the explicit extraction: candidates found twice (by neighbouring sub-patches or faces) merged.
#pragma once
#include <vector>

#include "core/extract_face_roots.h"

namespace pv {
namespace extract {

// Cluster index per candidate (clusters numbered in order of their first candidate): candidates closer than the
// sum of their uncertainty radii are one root.
std::vector<int> mergeCandidates(const std::vector<Candidate>& cands, int& clusterCount);

}  // namespace extract
}  // namespace pv
