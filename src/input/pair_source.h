// What the PV pair is made of before the derivation: v's reader and the second field's. The objective observer
// (--observer optimal) and Liutex (--w liutex) replace both with fields they compute from the whole field in memory,
// handed on as v and a w file, so the derivation, the mask, the kernel and the extraction take them unchanged.
#pragma once
#include <string>

#include "converter/convert.h"
#include "converter/series_convert.h"
#include "input/input.h"

namespace pv {

struct PairSource {
    ReaderFactory openV;
    std::string name;     // v in messages
    WChoice w;
    ReaderFactory openW;  // the second field: a w file's, dv/dt for w = Da; null for w = a, b and liutex
};

// Whether the input asks for a transformed pair: --observer optimal or --w liutex.
bool transformsPair(const InputOptions& in);

// Refuses, in one line, an observer where it has no meaning: an input without a time axis (one field has no dv/dt,
// and pvcast does not take it for steady), a container (it keeps v only near the plain cores), w other than a or Da
// (both are the observed material acceleration there), and nodes that are no fluid.
void checkObserver(const InputOptions& in);

// The pair of the flow the optimal observer sees, from v and dv/dt (ṽ and w̃ = D̃ṽ, core/observer.h), with a
// neighbourhood of `radius` voxels; computed on the first read, once for both readers.
PairSource observedPair(ReaderFactory openV, ReaderFactory openVt, const std::string& name, int radius);

// Liutex's pair (R, grad |R|) of v (core/liutex.h), computed on the first read, once for both readers.
PairSource liutexSource(ReaderFactory openV, const std::string& name);

// Step k of series snapshots as the input asks for it: its v with w (w = Da: dv/dt from the neighbouring steps),
// the observer's pair or Liutex's.
PairSource stepPair(const InputOptions& in, const SeriesFrames& f, std::size_t k);

// The pair of a named input (its selected step for series snapshots) where transformsPair; checkObserver first.
PairSource inputPair(const InputOptions& in, bool timeSeries);

// What a transformed pair's w is called: in the index of a converted series, and in the source key of its steps.
std::string transformName(const InputOptions& in);

}  // namespace pv
