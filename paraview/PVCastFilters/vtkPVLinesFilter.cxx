// PVLines' pipeline passes: ghost planes and a Z-slab split upstream, then derivePart and a part extraction.
#include "vtkPVLinesFilter.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <memory>
#include <vector>

#include "container/extract_lines.h"
#include "core/error.h"
#include "core/field_part.h"
#include "core/line_pieces.h"
#include "core/liutex.h"
#include "core/mask.h"
#include "core/observer.h"
#include "core/time_axis.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkExtentTranslator.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerRequestKey.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVCastJoin.h"
#include "vtkPVCastLines.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(vtkPVLinesFilter);

namespace {

pv::WChoice::Kind kindOf(const std::string& w) {
    return w == "a"        ? pv::WChoice::Acceleration
           : w == "b"      ? pv::WChoice::Jerk
           : w == "Da"     ? pv::WChoice::Material
           : w == "liutex" ? pv::WChoice::Liutex
                           : pv::WChoice::File;
}

// A 3-component point array as float32 samples over the input's extent: the array's own memory when it is float32
// (no copy), else a narrowed copy (as the CLI's readers narrow float64). NaN and Inf are refused, or with nanAsSolid
// mark their nodes as no fluid (all three components NaN, README "Solids"). Throws pv::Error on bad arrays.
struct FloatSamples {
    std::vector<float> copy;
    const float* data = nullptr;
    vtkIdType n = 0;
    // Values computed here (the observer's or Liutex's pair).
    explicit FloatSamples(std::vector<float> values) : copy(std::move(values)), data(copy.data()), n(vtkIdType(copy.size() / 3)) {}
    FloatSamples(vtkDataArray* a, const std::string& what, vtkIdType nodes, bool nanAsSolid = false) {
        if (!a) throw pv::Error("PVLines: the input has no point array " + what);
        const std::string name = a->GetName() ? a->GetName() : "";
        if (a->GetNumberOfComponents() != 3)
            throw pv::Error("PVLines: the point array '" + name + "' has " +
                            std::to_string(a->GetNumberOfComponents()) + " components; a vector field needs 3");
        n = a->GetNumberOfTuples();
        if (n != nodes)
            throw pv::Error("PVLines: the point array '" + name + "' holds " + std::to_string(n) + " tuples for " +
                            std::to_string(nodes) + " points");
        if (auto* f = vtkFloatArray::FastDownCast(a)) {
            data = f->GetPointer(0);
        } else {
            copy.resize(std::size_t(n) * 3);
            for (vtkIdType i = 0; i < n; ++i)
                for (int c = 0; c < 3; ++c) {
                    const double x = a->GetComponent(i, c);  // beyond float range: +-Inf, refused below
                    copy[std::size_t(i) * 3 + c] = std::abs(x) > FLT_MAX ? std::copysign(INFINITY, x) : float(x);
                }
            data = copy.data();
        }
        std::size_t bad = 0;
        for (std::size_t i = 0; i < std::size_t(n) * 3; ++i) bad += !std::isfinite(data[i]);
        if (bad && !nanAsSolid)
            throw pv::Error("PVLines: the point array '" + std::string(a->GetName() ? a->GetName() : "") +
                            "' contains " + std::to_string(bad) + " NaN/Inf values; refusing (NanAsSolid takes them for "
                            "nodes that are no fluid)");
        for (vtkIdType i = 0; bad && i < n; ++i)
            if (!std::isfinite(data[3 * i]) || !std::isfinite(data[3 * i + 1]) || !std::isfinite(data[3 * i + 2])) mark(i);
    }
    // Node i is no fluid.
    void mark(vtkIdType i) {
        if (copy.empty()) {
            copy.assign(data, data + std::size_t(n) * 3);
            data = copy.data();
        }
        for (int c = 0; c < 3; ++c) copy[std::size_t(i) * 3 + c] = NAN;
    }
};

// Marks the nodes a blanking array leaves out: MaskArray by name (nonzero is fluid), else VTK's vtkGhostType
// (HIDDENPOINT) or vtkValidPointMask (0 where vtkProbeFilter found no data) where the input has them.
void markBlanked(vtkImageData* img, const std::string& maskArray, FloatSamples& v) {
    vtkPointData* pd = img->GetPointData();
    vtkDataArray* m = nullptr;
    bool ghost = false;
    if (!maskArray.empty()) {
        m = pd->GetArray(maskArray.c_str());
        if (!m) throw pv::Error("PVLines: the input has no point array '" + maskArray + "' for MaskArray");
        ghost = maskArray == "vtkGhostType";
    } else if ((m = pd->GetArray("vtkGhostType"))) {
        ghost = true;
    } else {
        m = pd->GetArray("vtkValidPointMask");
    }
    if (!m) return;
    if (m->GetNumberOfComponents() != 1 || m->GetNumberOfTuples() != v.n)
        throw pv::Error("PVLines: the mask array '" + std::string(m->GetName()) + "' needs one value per point");
    for (vtkIdType i = 0; i < v.n; ++i) {
        const double x = m->GetComponent(i, 0);
        if (ghost ? (int(x) & 2) != 0 : !(x != 0)) v.mark(i);
    }
}

// The samples as a grid on the lattice (one piece holds the whole field).
pv::Grid gridOf(const pv::Lattice& L, const float* data) {
    pv::Grid g(L, 3);
    std::copy(data, data + g.data.size(), g.data.begin());
    return g;
}

// The transformed pairs of input/pair_source.h, made from the whole field as the CLI makes them: the optimal
// observer's (v~, w~ = D~v~ from v and dv/dt) and Liutex's (R and grad |R|; nodes where R is undefined are no fluid
// in both, as the CLI's readers of the pair mark them). They replace v and take the place of a w array.
std::vector<float> transformPair(const pv::Lattice& L, FloatSamples& v, const std::vector<float>& dvdt, bool observer,
                                 int radius) {
    for (std::size_t i = 0; i < std::size_t(v.n) * 3; ++i)
        if (!std::isfinite(v.data[i]))
            throw pv::Error(std::string("PVLines: ") + (observer ? "Observer optimal" : "W = liutex") +
                            " needs the flow at every point; the input has points that are no fluid");
    if (observer) {
        pv::ObservedFlow f = pv::observeOptimal(gridOf(L, v.data), gridOf(L, dvdt.data()), radius);
        v = FloatSamples(std::move(f.v.data));
        return std::move(f.w.data);
    }
    pv::LiutexPair p = pv::liutexPair(gridOf(L, v.data));
    std::vector<float>& R = p.R.data;
    std::vector<float>& w = p.gradMagnitude.data;
    for (std::size_t q = 0; q < R.size(); q += 3) {
        const bool fluid = std::isfinite(R[q]);
        for (int c = 0; c < 3; ++c) {
            R[q + c] = fluid ? (std::isfinite(R[q + c]) ? R[q + c] : 0.f) : NAN;
            w[q + c] = fluid ? (std::isfinite(w[q + c]) ? w[q + c] : 0.f) : NAN;
        }
    }
    v = FloatSamples(std::move(R));
    return std::move(w);
}

// rms|v| and rms|w| over the fluid nodes from the reduced per-plane sums (see addPlaneSums), added in plane order
// as deriveFields adds them.
std::array<double, 2> planeRms(const std::vector<double>& total, std::size_t D) {
    double s[4] = {0, 0, 0, 0};
    for (int q = 0; q < 4; ++q)
        for (std::size_t z = 0; z < D; ++z) s[q] += total[q * D + z];
    return {s[2] > 0 ? std::sqrt(s[0] / s[2]) : 0.0, s[3] > 0 ? std::sqrt(s[1] / s[3]) : 0.0};
}

// Nodes a piece owns along one axis: its cells [lo, hi), and the last node where it holds the last cell.
void ownedNodes(int lo, int hi, int dims, int& n0, int& n1) {
    n0 = lo;
    n1 = hi == dims - 1 ? dims : hi;
}

}  // namespace

vtkPVLinesFilter::vtkPVLinesFilter() {
    SetNumberOfInputPorts(1);
    SetNumberOfOutputPorts(1);
    SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::VECTORS);
    // Playing forward, the next frame's stencil shares two steps with this one's.
    CacheData = true;
    NumberOfCacheEntries = 3;
}

void vtkPVLinesFilter::PrintSelf(ostream& os, vtkIndent indent) {
    Superclass::PrintSelf(os, indent);
    os << indent << "W: " << W << "\n" << indent << "Tolerance: " << Tolerance << "\n"
       << indent << "MinSwirl: " << MinSwirl << "\n" << indent << "MinStrength: " << MinStrength << "\n"
       << indent << "Reconstruction: " << Reconstruction << "\n"
       << indent << "MaskArray: " << MaskArray << "\n" << indent << "NanAsSolid: " << NanAsSolid << "\n"
       << indent << "Observer: " << Observer << "\n" << indent << "ObserverRadius: " << ObserverRadius << "\n";
}

int vtkPVLinesFilter::GhostLevels() const {
    const pv::WChoice::Kind k = kindOf(W);
    return pv::derivativeReach(k == pv::WChoice::Liutex || Observer == "optimal" ? pv::WChoice::File : k) + pv::kLineMargin;
}

bool vtkPVLinesFilter::NeedsTimeDerivative() const { return kindOf(W) == pv::WChoice::Material || Observer == "optimal"; }

int vtkPVLinesFilter::FillInputPortInformation(int, vtkInformation* info) {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    return 1;
}

int vtkPVLinesFilter::FillOutputPortInformation(int, vtkInformation* info) {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
    return 1;
}

void vtkPVLinesFilter::RequestPiece(vtkInformation* inInfo, vtkInformation* outInfo) const {
    using SDDP = vtkStreamingDemandDrivenPipeline;
    inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()));
    inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES()));
    inInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), GhostLevels());
    // Whole xy planes per piece while there are cell layers enough (beyond, the translator splits y as well): each
    // rank then sums the residual scale's planes exactly as one process does.
    inInfo->Set(vtkExtentTranslator::UPDATE_SPLIT_MODE(), vtkExtentTranslator::Z_SLAB_MODE);
}

vtkTypeBool vtkPVLinesFilter::ProcessRequest(vtkInformation* request, vtkInformationVector** in, vtkInformationVector* out) {
    const vtkTypeBool r = Superclass::ProcessRequest(request, in, out);
    if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
        RequestPiece(in[0]->GetInformationObject(0), out->GetInformationObject(0));
    return r;
}

int vtkPVLinesFilter::RequestUpdateExtent(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
    vtkInformation* outInfo = out->GetInformationObject(0);
    vtkInformation* inInfo = in[0]->GetInformationObject(0);
    using SDDP = vtkStreamingDemandDrivenPipeline;
    RequestPiece(inInfo, outInfo);
    // The time shown first; for W = Da its stencil's other steps after it.
    const bool timed = outInfo->Has(SDDP::UPDATE_TIME_STEP());
    const double t = timed ? outInfo->Get(SDDP::UPDATE_TIME_STEP()) : 0.0;
    std::vector<double> times{t};
    StencilWeights.clear();
    if (NeedsTimeDerivative()) {
        const int n = inInfo->Length(SDDP::TIME_STEPS());
        if (n < 2) {
            vtkErrorMacro(<< "PVLines: " << (kindOf(W) == pv::WChoice::Material ? "W = Da" : "Observer optimal")
                          << " needs time-varying input (at least 2 time steps, for dv/dt); this input has " << n);
            return 0;
        }
        try {
            const double* steps = inInfo->Get(SDDP::TIME_STEPS());
            const pv::TimeAxis axis(std::vector<double>(steps, steps + n), "PVLines' input");
            const std::size_t k = axis.nearest(timed ? t : steps[0]);
            times[0] = axis.times()[k];
            const pv::TimeStencil st = pv::timeDerivativeStencil(axis, k);
            double largest = 0;
            for (int a = 0; a < st.count; ++a) largest = std::max(largest, std::abs(st.weight[a]));
            for (int a = 0; a < st.count; ++a)
                if (std::abs(st.weight[a]) > 1e-9 * largest) {  // central differences weigh the middle step nothing
                    times.push_back(axis.times()[st.step[a]]);
                    StencilWeights.push_back(st.weight[a]);
                }
        } catch (const std::exception& e) {
            vtkErrorMacro(<< e.what());
            return 0;
        }
    }
    inInfo->Set(vtkMultiTimeStepAlgorithm::UPDATE_TIME_STEPS(), times.data(), int(times.size()));
    return 1;
}

int vtkPVLinesFilter::Execute(vtkInformation*, const std::vector<vtkSmartPointer<vtkDataObject>>& inputs,
                              vtkInformationVector* out) {
    std::vector<vtkImageData*> steps;
    for (const auto& d : inputs) steps.push_back(vtkImageData::SafeDownCast(d));
    if (steps.empty() || std::find(steps.begin(), steps.end(), nullptr) != steps.end()) {
        vtkErrorMacro(<< "PVLines: the input is not image data");
        return 0;
    }
    vtkInformation* outInfo = out->GetInformationObject(0);
    vtkPolyData* output = vtkPolyData::GetData(out);
    const int ok = Extract(steps[0], std::vector<vtkImageData*>(steps.begin() + 1, steps.end()), StencilWeights, outInfo, output);
    if (ok && steps[0]->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()))
        output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), steps[0]->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()));
    return ok;
}

int vtkPVLinesFilter::Extract(vtkImageData* img, const std::vector<vtkImageData*>& others, const std::vector<double>& weights,
                              vtkInformation* outInfo, vtkPolyData* output) {
    using SDDP = vtkStreamingDemandDrivenPipeline;
    const int piece = outInfo->Get(SDDP::UPDATE_PIECE_NUMBER());
    const int pieces = outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES());
    vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
    const bool distributed = pieces > 1 && controller && controller->GetNumberOfProcesses() == pieces;

    int whole[6], ext[6], owned[6] = {0, -1, 0, -1, 0, -1};
    GetInputInformation(0, 0)->Get(SDDP::WHOLE_EXTENT(), whole);
    img->GetExtent(ext);
    vtkNew<vtkExtentTranslator> translator;
    const bool hasCells =
        translator->PieceToExtentThreadSafe(piece, pieces, 0, whole, owned, vtkExtentTranslator::Z_SLAB_MODE, 0) != 0;

    // Every step below that may fail on one rank only is followed by a collective that tells the others, so all
    // ranks stop together instead of waiting for one that gave up.
    auto agree = [&](const std::string& failure) {
        double bad = failure.empty() ? 0 : 1, any = bad;
        if (distributed) controller->AllReduce(&bad, &any, 1, vtkCommunicator::MAX_OP);
        if (any == 0) return true;
        vtkErrorMacro(<< (failure.empty() ? std::string("PVLines failed on another rank") : failure));
        return false;
    };
    pv::LineOptions lo;
    lo.tolerance = Tolerance;
    lo.minStrength = MinStrength;
    lo.minSwirl = MinSwirl;
    pv::Lattice L;
    pv::ExtractPart part;
    pv::FieldSet fs;
    bool empty = true;
    std::string failure;
    const pv::WChoice::Kind kind = kindOf(W);
    const bool observer = Observer == "optimal";
    const bool transformed = observer || kind == pv::WChoice::Liutex;
    // What the derivation sees: a transformed pair is v and a w array, as the CLI hands it on.
    const pv::WChoice::Kind derived = transformed ? pv::WChoice::File : kind;
    for (int a = 0; a < 3; ++a) L.dims[a] = whole[2 * a + 1] - whole[2 * a] + 1;
    // Per plane: the sums of |v|^2 and |w|^2 over the nodes this piece owns, then their fluid nodes.
    const std::size_t D = std::size_t(std::max(L.dims[2], 0));
    std::vector<double> sums(4 * D, 0.0);
    std::unique_ptr<FloatSamples> v, w;  // the input's arrays, kept from the units' pass to the derivation
    std::vector<float> dvdt;             // W = Da: the stencil's sum over the neighbouring steps
    pv::NodeBox inBox, box;
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0, z0 = 0, z1 = 0;  // the nodes this piece owns
    // Per-plane sums of squares over the owned nodes of `data` (3 floats per node on `b`) and their fluid nodes,
    // into sums[0..D) and [2D..3D) (`first`) or [D..2D) and [3D..4D): added in plane order afterwards, they give the
    // whole lattice's, as one process. Nodes that are no fluid (NaN) add nothing to either.
    auto addPlaneSums = [&](auto nodeRow, const pv::NodeBox& b, bool first) {
        const bool wholePlanes = x0 == 0 && x1 == L.dims[0] && y0 == 0 && y1 == L.dims[1] && b.lo[0] == 0 &&
                                 b.lo[1] == 0 && b.size[0] == L.dims[0] && b.size[1] == L.dims[1];
        for (int z = z0; z < z1; ++z) {
            const int k = z - b.lo[2];
            double sum = 0, fluid = 0;
            for (int y = y0; y < y1; ++y)
                fluid += double(pv::fluidNodes(nodeRow(x0 - b.lo[0], y - b.lo[1], k), std::size_t(x1 - x0), 3));
            if (wholePlanes) {
                sum = pv::sumSquares(nodeRow(0, 0, k), 3 * std::size_t(L.dims[0]) * L.dims[1]);
            } else {  // a piece split across planes: the same sums, in another order
                for (int y = y0; y < y1; ++y)
                    sum += pv::sumSquares(nodeRow(x0 - b.lo[0], y - b.lo[1], k), 3 * std::size_t(x1 - x0));
            }
            sums[(first ? 0 : D) + std::size_t(z)] = sum;
            sums[(first ? 2 * D : 3 * D) + std::size_t(z)] = fluid;
        }
    };
    auto inputRow = [&](const float* data) {
        return [&inBox, data](int i, int j, int k) {
            return data + 3 * ((std::size_t(k) * inBox.size[1] + j) * inBox.size[0] + i);
        };
    };
    try {
        lo.cubic = pv::isCubicReconstruction(Reconstruction);
        if (Observer != "none" && Observer != "optimal")
            throw pv::Error("PVLines: Observer must be none or optimal, got '" + Observer + "'");
        if (observer && kind != pv::WChoice::Acceleration && kind != pv::WChoice::Material)
            throw pv::Error("PVLines: Observer optimal takes W = a or Da (the observed material acceleration is w "
                            "there); got W = " + W);
        if (observer && !(ObserverRadius >= 1 && ObserverRadius <= 64))
            throw pv::Error("PVLines: ObserverRadius must be an integer from 1 to 64, got " + std::to_string(ObserverRadius));
        // The pair is made from the whole field; its box sums would need ObserverRadius more ghost planes, and
        // each rank's sums in another order would move the lines by rounding, so it runs on one rank.
        if (transformed && pieces > 1)
            throw pv::Error(std::string("PVLines: ") + (observer ? "Observer optimal" : "W = liutex") +
                            " runs on one rank (its fields are made from the whole field); this pipeline has " +
                            std::to_string(pieces) + " pieces");
        if (pieces > 1 && !distributed)
            throw pv::Error("PVLines: " + std::to_string(pieces) + " pieces in one process; the residual scale needs "
                            "every piece at once (run one piece per MPI rank)");
        if (!img->GetDirectionMatrix()->IsIdentity())
            throw pv::Error("PVLines: image data with a direction matrix is not supported");
        double o[3], s[3];
        img->GetOrigin(o);
        img->GetSpacing(s);
        for (int a = 0; a < 3; ++a) {
            L.spacing[a] = s[a];
            L.origin[a] = o[a] + whole[2 * a] * s[a];
        }
        pv::checkLineInput(L, lo);  // the CLI's checks and words, before anything is split or read
        int association = -1;
        vtkDataArray* vectors = GetInputArrayToProcess(0, img, association);
        if (vectors && association != vtkDataObject::FIELD_ASSOCIATION_POINTS)
            throw pv::Error("PVLines: the vectors '" + std::string(vectors->GetName() ? vectors->GetName() : "") +
                            "' are cell data; PVLines needs them on the points (apply Cell Data to Point Data first)");
        for (int a = 0; a < 3; ++a) {
            inBox.lo[a] = ext[2 * a] - whole[2 * a];
            inBox.size[a] = ext[2 * a + 1] - ext[2 * a] + 1;
            part.ownedLo[a] = hasCells ? owned[2 * a] - whole[2 * a] : 0;
            part.ownedHi[a] = hasCells ? owned[2 * a + 1] - whole[2 * a] : 0;
        }
        // The owned cells and kLineMargin more on every side (clipped at the lattice), as nodes.
        for (int a = 0; a < 3; ++a) {
            box.lo[a] = std::max(0, part.ownedLo[a] - pv::kLineMargin);
            box.size[a] = std::min(L.dims[a] - 1, part.ownedHi[a] + pv::kLineMargin) - box.lo[a] + 1;
        }
        empty = part.ownedLo[0] == part.ownedHi[0] || part.ownedLo[1] == part.ownedHi[1] ||
                part.ownedLo[2] == part.ownedHi[2];
        if (!empty) {
            ownedNodes(part.ownedLo[0], part.ownedHi[0], L.dims[0], x0, x1);
            ownedNodes(part.ownedLo[1], part.ownedHi[1], L.dims[1], y0, y1);
            ownedNodes(part.ownedLo[2], part.ownedHi[2], L.dims[2], z0, z1);
            v = std::make_unique<FloatSamples>(vectors, "of vectors", img->GetNumberOfPoints(), NanAsSolid != 0);
            markBlanked(img, MaskArray, *v);
            if (derived == pv::WChoice::File && !transformed)
                w = std::make_unique<FloatSamples>(img->GetPointData()->GetArray(W.c_str()), "'" + W + "'",
                                                   img->GetNumberOfPoints());
            if (NeedsTimeDerivative()) {
                // dv/dt on this piece's extent: every step of the stencil came with the same extent.
                if (others.size() != weights.size() || others.empty())
                    throw pv::Error("PVLines: dv/dt got " + std::to_string(others.size()) + " neighbouring time steps");
                dvdt.assign(std::size_t(img->GetNumberOfPoints()) * 3, 0.f);
                for (std::size_t q = 0; q < others.size(); ++q) {
                    int e[6];
                    others[q]->GetExtent(e);
                    if (!std::equal(e, e + 6, ext)) throw pv::Error("PVLines: a neighbouring time step came with another extent");
                    FloatSamples u(GetInputArrayToProcess(0, others[q]), "of vectors at a neighbouring time step",
                                   others[q]->GetNumberOfPoints());
                    const float wq = float(weights[q]);
                    for (std::size_t i = 0; i < dvdt.size(); ++i) dvdt[i] += wq * u.data[i];
                }
            }
            if (transformed) {
                w = std::make_unique<FloatSamples>(transformPair(L, *v, dvdt, observer, ObserverRadius));
                dvdt.clear();
            }
            // This piece's share of the units (core/fields.h unitOf of the whole lattice's rms): v and a user's w
            // as given (or as transformed).
            addPlaneSums(inputRow(v->data), inBox, true);
            if (w) addPlaneSums(inputRow(w->data), inBox, false);
        }
    } catch (const std::exception& e) {
        failure = e.what();
    }
    if (!agree(failure)) return 0;
    // Sums from every rank, added in plane order (as deriveFields does over the whole lattice); a piece cannot know
    // the units itself, and ranks that normalised differently would find other lines.
    double vUnit = 1, fileUnit = 1;
    {
        std::vector<double> total = sums;
        if (distributed)
            controller->AllReduce(sums.data(), total.data(), vtkIdType(sums.size()), vtkCommunicator::SUM_OP);
        const std::array<double, 2> rms = planeRms(total, D);
        vUnit = pv::unitOf(rms[0]);
        if (derived == pv::WChoice::File) fileUnit = pv::unitOf(rms[1]);
    }
    std::fill(sums.begin(), sums.end(), 0.0);
    try {
        if (!empty) {
            try {
                // dv/dt for Da is divided by vUnit^2 (core/fields.h secondUnitOf), a user's w by its own unit.
                const float* second = w ? w->data : dvdt.empty() ? nullptr : dvdt.data();
                fs = pv::derivePart(L, v->data, inBox, box, derived, second, false, vUnit,
                                    pv::secondUnitOf(derived, vUnit, fileUnit));
            } catch (const pv::Error&) {
                throw pv::Error("PVLines: the input piece lacks the " + std::to_string(GhostLevels()) +
                                " ghost node planes w = " + W + " needs (upstream ignored the ghost-level request)");
            }
            part.whole = L;
            part.offset = box.lo;
            // This piece's share of the scales: per-plane sums of the normalised |v|^2 and |w|^2.
            auto gridRow = [](const pv::Grid& g) {
                return [&g](int i, int j, int k) { return g.at(i, j, k); };
            };
            addPlaneSums(gridRow(fs.v), box, true);
            addPlaneSums(gridRow(fs.w), box, false);
        }
    } catch (const std::exception& e) {
        failure = e.what();
    }
    if (!agree(failure)) return 0;
    std::vector<double> total = sums;
    if (distributed) controller->AllReduce(sums.data(), total.data(), vtkIdType(sums.size()), vtkCommunicator::SUM_OP);
    // The scales as deriveFields computes them.
    const std::array<double, 2> rms = planeRms(total, D);
    const double sv = rms[0], sw = rms[1];
    fs.fScale = sv > 0 && sw > 0 ? sv * sw : 1.0;
    fs.vScale = sv;
    std::vector<pv::PolyLine> lines;
    try {
        if (!empty) lines = pv::extractFieldLines(fs, lo, part).lines;
    } catch (const std::exception& e) {
        failure = e.what();
    }
    if (!agree(failure)) return 0;
    try {
        if (distributed) lines = pvcastJoinAcrossRanks(std::move(lines), part, !empty, controller);
        pv::keepSwirling(lines, MinSwirl);
        pvcastLinesToPolyData(lines, output);
        // Which piece this is: the point extent it owns and the one its input held (owned plus ghost planes).
        vtkNew<vtkIntArray> info;
        info->SetName("pvcast_piece");
        for (int q = 0; q < 6; ++q) info->InsertNextValue(owned[q]);
        for (int q = 0; q < 6; ++q) info->InsertNextValue(ext[q]);
        output->GetFieldData()->AddArray(info);
    } catch (const std::exception& e) {
        vtkErrorMacro(<< e.what());
        return 0;
    }
    return 1;
}
