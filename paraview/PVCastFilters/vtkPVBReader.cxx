// vtkPVBReader: opens the container (or series) once per file name; each update extracts this piece's cell layers.
#include "vtkPVBReader.h"

#include <map>
#include <vector>

#include "container/extract_lines.h"
#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "container/series_lines.h"
#include "core/error.h"
#include "core/line_pieces.h"
#include "vtkCommunicator.h"
#include "vtkDataObject.h"
#include "vtkExecutive.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutlineSource.h"
#include "vtkPVCastJoin.h"
#include "vtkPVCastLines.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(vtkPVBReader);

struct vtkPVBReader::Tracks {
    std::string key;  // the options and piece the cached lines were extracted with
    std::map<std::size_t, std::vector<pv::PolyLine>> steps;
    std::unique_ptr<pv::LineTracker> tracker;  // its step before is the last one cached
};

namespace {

// The ranks agree on a failure before anything collective: every rank throws when any failed.
void agree(const std::string& failure, vtkMultiProcessController* controller) {
    double bad = failure.empty() ? 0 : 1, any = bad;
    if (controller) controller->AllReduce(&bad, &any, 1, vtkCommunicator::MAX_OP);
    if (any != 0) throw pv::Error(failure.empty() ? std::string("the .pvb reader failed on another rank") : failure);
}

// Piece p of n extracts cell layers [p * cells / n, (p + 1) * cells / n): together, every layer once.
pv::ExtractPart pieceOf(const pv::Lattice& L, int piece, int pieces) {
    const long cells = L.dims[2] - 1;
    const int z0 = int(cells * piece / pieces), z1 = int(cells * (piece + 1) / pieces);
    return pv::ExtractPart{L, {0, 0, 0}, {0, 0, z0}, {L.dims[0] - 1, L.dims[1] - 1, z1}};
}

}  // namespace

vtkPVBReader::vtkPVBReader() : Tracked(std::make_unique<Tracks>()) {
    SetNumberOfInputPorts(0);
    SetNumberOfOutputPorts(2);
}

vtkPVBReader::~vtkPVBReader() = default;

void vtkPVBReader::PrintSelf(ostream& os, vtkIndent indent) {
    Superclass::PrintSelf(os, indent);
    os << indent << "FileName: " << FileName << "\n" << indent << "Tolerance: " << Tolerance << "\n"
       << indent << "MinSwirl: " << MinSwirl << "\n" << indent << "MinStrength: " << MinStrength << "\n"
       << indent << "Reconstruction: " << Reconstruction << "\n" << indent << "SlabCells: " << SlabCells << "\n";
}

int vtkPVBReader::CanReadFile(const char* name) { return name && (pv::isPvbFile(name) || pv::isPvbSeries(name)) ? 1 : 0; }

const pv::PvbFile& vtkPVBReader::File(std::size_t step) {
    if (OpenedName != FileName) {
        Opened.reset();
        Series.reset();
        Tracked = std::make_unique<Tracks>();
        if (pv::isPvbSeries(FileName)) Series = std::make_shared<const pv::PvbSeries>(FileName);
        OpenedName = FileName;
    }
    if (!Series) {
        if (!Opened) Opened = std::make_shared<const pv::PvbFile>(FileName);
        return *Opened;
    }
    if (!Opened || OpenedStep != step) {
        Opened = Series->openStep(step);
        OpenedStep = step;
    }
    return *Opened;
}

void vtkPVBReader::TrackedLines(std::size_t k, int piece, int pieces, vtkMultiProcessController* controller,
                                vtkPolyData* out) {
    pv::LineOptions o;
    o.tolerance = Tolerance;
    o.minStrength = MinStrength;
    o.minSwirl = MinSwirl;
    o.cubic = pv::isCubicReconstruction(Reconstruction);
    const std::string key = std::to_string(Tolerance) + " " + std::to_string(MinStrength) + " " +
                            std::to_string(MinSwirl) + " " + Reconstruction + " " + std::to_string(SlabCells) + " " +
                            std::to_string(piece) + " " + std::to_string(pieces);
    Tracks& t = *Tracked;
    if (key != t.key || !t.tracker) {
        t.key = key;
        t.steps.clear();
        t.tracker = std::make_unique<pv::LineTracker>(Series->lattice());
    }
    std::size_t from = 0;
    while (from <= k && t.steps.count(from)) ++from;
    const pv::ExtractPart part = pieceOf(Series->lattice(), piece, pieces);
    const bool hasCells = part.ownedHi[2] > part.ownedLo[2];
    for (std::size_t j = from; j <= k; ++j) {
        std::vector<pv::PolyLine> lines;
        std::string failure;
        try {
            if (hasCells) {
                pv::ExtractResult r = pv::extractStepLines(*Series, j, o, part.ownedLo[2], part.ownedHi[2], SlabCells);
                for (const std::string& n : r.notes)
                    if (piece == 0 && j == 0) vtkWarningMacro(<< n);
                lines = std::move(r.lines);
            }
        } catch (const std::exception& e) {
            failure = e.what();
        }
        agree(failure, controller);
        if (controller) {
            lines = pvcastJoinAcrossRanks(std::move(lines), part, hasCells, controller);
            pv::keepSwirling(lines, MinSwirl);  // whole lines now; a piece of the range has none applied
            std::size_t first = 0;
            std::vector<pv::PolyLine> all = pvcastGatherLines(lines, controller, first);
            t.tracker->track(all);
            for (std::size_t i = 0; i < lines.size(); ++i) lines[i].track = all[first + i].track;
        } else {
            t.tracker->track(lines);
        }
        t.steps[j] = std::move(lines);
    }
    pvcastLinesToPolyData(t.steps.at(k), out);
}

int vtkPVBReader::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) {
    try {
        File(0);
    } catch (const std::exception& e) {
        vtkErrorMacro(<< e.what());
        return 0;
    }
    for (int p = 0; p < 2; ++p) {
        vtkInformation* info = out->GetInformationObject(p);
        info->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
        if (!Series) {
            info->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
            info->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
            continue;
        }
        const std::vector<double>& t = Series->axis().times();
        info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), t.data(), int(t.size()));
        const double range[2] = {t.front(), t.back()};
        info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    }
    return 1;
}

int vtkPVBReader::RequestData(vtkInformation* request, vtkInformationVector**, vtkInformationVector* out) {
    using SDDP = vtkStreamingDemandDrivenPipeline;
    // The piece asked for is on the port that asked (the outline's port may ask first); both outputs serve it.
    const int port = request->Has(vtkExecutive::FROM_OUTPUT_PORT()) ? request->Get(vtkExecutive::FROM_OUTPUT_PORT()) : 0;
    vtkInformation* info = out->GetInformationObject(port > 0 ? port : 0);
    const int piece = info->Get(SDDP::UPDATE_PIECE_NUMBER()), pieces = info->Get(SDDP::UPDATE_NUMBER_OF_PIECES());
    vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
    const bool distributed = pieces > 1 && controller && controller->GetNumberOfProcesses() == pieces;
    // Opening and extracting may fail on one rank only; the join is collective, so the ranks agree first.
    std::string failure;
    std::vector<pv::PolyLine> lines;
    pv::ExtractPart part;
    bool hasCells = false;
    std::size_t step = 0;
    pv::LineOptions o;
    o.tolerance = Tolerance;
    o.minStrength = MinStrength;
    o.minSwirl = MinSwirl;
    try {
        o.cubic = pv::isCubicReconstruction(Reconstruction);
        File(0);
        if (Series && info->Has(SDDP::UPDATE_TIME_STEP())) step = Series->axis().nearest(info->Get(SDDP::UPDATE_TIME_STEP()));
        const pv::PvbFile& file = File(step);
        const pv::Lattice& L = file.info().lattice;
        part = pieceOf(L, piece, pieces);
        hasCells = part.ownedHi[2] > part.ownedLo[2];
        pv::checkLineInput(L, o);
        if (!Series && hasCells) {
            pv::ExtractResult r = pv::extractContainerLines(file, o, part.ownedLo[2], part.ownedHi[2], SlabCells);
            for (const std::string& n : r.notes)
                if (piece == 0) vtkWarningMacro(<< n);
            lines = std::move(r.lines);
        }
    } catch (const std::exception& e) {
        failure = e.what();
    }
    try {
        agree(failure, distributed ? controller : nullptr);
        const pv::Lattice& L = File(step).info().lattice;
        if (Series) {
            TrackedLines(step, piece, pieces, distributed ? controller : nullptr, vtkPolyData::GetData(out, 0));
            const double t = Series->axis().times()[step];
            for (int p = 0; p < 2; ++p) vtkDataObject::GetData(out, p)->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
        } else {
            if (distributed) {
                lines = pvcastJoinAcrossRanks(std::move(lines), part, hasCells, controller);
                pv::keepSwirling(lines, MinSwirl);  // whole lines now; a piece of the range has none applied
            }
            pvcastLinesToPolyData(lines, vtkPolyData::GetData(out, 0));
        }
        if (piece == 0) {
            const pv::Vec3d hi = L.upper();
            vtkNew<vtkOutlineSource> outline;
            outline->SetBounds(L.origin[0], hi[0], L.origin[1], hi[1], L.origin[2], hi[2]);
            outline->Update();
            vtkPolyData::GetData(out, 1)->ShallowCopy(outline->GetOutput());
        }
    } catch (const std::exception& e) {
        vtkErrorMacro(<< e.what());
        return 0;
    }
    return 1;
}
