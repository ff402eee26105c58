// The pieces of a distributed extraction joined across MPI ranks, so every rank outputs whole lines.
#pragma once
#include <vector>

#include "core/extract.h"

class vtkMultiProcessController;

// Collective: every rank of `controller` calls it, with the pieces its part extraction found (`hasPart` false for a
// rank that owns no cells). Pieces that may continue on another rank (reachesPartBorder) are joined by one plan
// that every rank computes from all ranks' piece ends (an all-gather of two points per such piece); a joined line
// lives on the rank that holds its first piece, which receives the line's other pieces (one gather per rank that
// receives any). Returns this rank's lines: its pieces no other continues, and the joined lines it owns.
std::vector<pv::PolyLine> pvcastJoinAcrossRanks(std::vector<pv::PolyLine> pieces, const pv::ExtractPart& part,
                                                bool hasPart, vtkMultiProcessController* controller);

// Collective: every rank's `mine`, in rank order, on every rank (an all-gather of whole lines: what tracking a
// series' step across the ranks needs); `first` gets the index of this rank's first line in the result.
std::vector<pv::PolyLine> pvcastGatherLines(const std::vector<pv::PolyLine>& mine,
                                            vtkMultiProcessController* controller, std::size_t& first);
