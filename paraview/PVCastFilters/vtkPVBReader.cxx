// vtkPVBReader: opens the container once per file name; each update extracts this piece's cell layers.
#include "vtkPVBReader.h"

#include <map>
#include <vector>

#include "container/box_fields.h"
#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "core/line_pieces.h"
#include "core/line_tracks.h"
#include "vtkDataObject.h"
#include "vtkExecutive.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutlineSource.h"
#include "vtkPVCastLines.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(vtkPVBReader);

struct vtkPVBReader::Tracks {
    std::string key;  // the options and piece the cached lines were extracted with
    std::map<std::size_t, std::vector<pv::PolyLine>> steps;
    long long next = 0;
};

vtkPVBReader::vtkPVBReader() : Tracked(std::make_unique<Tracks>()) {
    SetNumberOfInputPorts(0);
    SetNumberOfOutputPorts(2);
}

vtkPVBReader::~vtkPVBReader() = default;

void vtkPVBReader::PrintSelf(ostream& os, vtkIndent indent) {
    Superclass::PrintSelf(os, indent);
    os << indent << "FileName: " << FileName << "\n" << indent << "Tolerance: " << Tolerance << "\n"
       << indent << "MinSwirl: " << MinSwirl << "\n" << indent << "SlabCells: " << SlabCells << "\n";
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

void vtkPVBReader::TrackedLines(std::size_t k, int z0, int z1, vtkPolyData* out) {
    const std::string key = std::to_string(Tolerance) + " " + std::to_string(MinSwirl) + " " + std::to_string(SlabCells) +
                            " " + std::to_string(z0) + " " + std::to_string(z1);
    Tracks& t = *Tracked;
    if (key != t.key) t = Tracks{key, {}, 0};
    std::size_t from = 0;
    while (from <= k && t.steps.count(from)) ++from;
    for (std::size_t j = from; j <= k; ++j) {
        pv::ExtractOptions eo;
        eo.tolerance = Tolerance;
        pv::ExtractResult r;
        if (z1 > z0) r = pv::extractContainer(File(j), eo, z0, z1, SlabCells);
        pv::keepSwirling(r.lines, MinSwirl);
        static const std::vector<pv::PolyLine> none;
        pv::assignTracks(j == 0 ? none : t.steps.at(j - 1), r.lines, Series->lattice(), t.next);
        t.steps[j] = std::move(r.lines);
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
    try {
        File(0);
        std::size_t step = 0;
        if (Series && info->Has(SDDP::UPDATE_TIME_STEP())) step = Series->axis().nearest(info->Get(SDDP::UPDATE_TIME_STEP()));
        const pv::PvbFile& file = File(step);
        const pv::Lattice& L = file.info().lattice;
        // Piece p extracts cell layers [p * cells / n, (p + 1) * cells / n): together, every layer once.
        const long cells = L.dims[2] - 1;
        const int z0 = int(cells * piece / pieces), z1 = int(cells * (piece + 1) / pieces);
        if (Series) {
            TrackedLines(step, z0, z1, vtkPolyData::GetData(out, 0));
            const double t = Series->axis().times()[step];
            for (int p = 0; p < 2; ++p) vtkDataObject::GetData(out, p)->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
        } else {
            pv::ExtractOptions eo;
            eo.tolerance = Tolerance;
            pv::ExtractResult r;
            if (z1 > z0) r = pv::extractContainer(file, eo, z0, z1, SlabCells);
            pv::keepSwirling(r.lines, MinSwirl);
            pvcastLinesToPolyData(r.lines, vtkPolyData::GetData(out, 0));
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
