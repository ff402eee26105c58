// vtkPVBReader: opens the container once per file name; each update extracts this piece's cell layers.
#include "vtkPVBReader.h"

#include "container/extract_lines.h"
#include "container/pvb_file.h"
#include "core/line_pieces.h"
#include "vtkCommunicator.h"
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

vtkPVBReader::vtkPVBReader() {
    SetNumberOfInputPorts(0);
    SetNumberOfOutputPorts(2);
}

vtkPVBReader::~vtkPVBReader() = default;

void vtkPVBReader::PrintSelf(ostream& os, vtkIndent indent) {
    Superclass::PrintSelf(os, indent);
    os << indent << "FileName: " << FileName << "\n" << indent << "Tolerance: " << Tolerance << "\n"
       << indent << "MinSwirl: " << MinSwirl << "\n" << indent << "MinStrength: " << MinStrength << "\n"
       << indent << "SlabCells: " << SlabCells << "\n";
}

int vtkPVBReader::CanReadFile(const char* name) { return name && pv::isPvbFile(name) ? 1 : 0; }

const pv::PvbFile& vtkPVBReader::File() {
    if (!Opened || OpenedName != FileName) {
        Opened = std::make_shared<const pv::PvbFile>(FileName);
        OpenedName = FileName;
    }
    return *Opened;
}

int vtkPVBReader::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) {
    for (int p = 0; p < 2; ++p)
        out->GetInformationObject(p)->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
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
    pv::LineOptions o;
    o.tolerance = Tolerance;
    o.minStrength = MinStrength;
    o.minSwirl = MinSwirl;
    try {
        const pv::PvbFile& file = File();
        const pv::Lattice& L = file.info().lattice;
        // Piece p extracts cell layers [p * cells / n, (p + 1) * cells / n): together, every layer once.
        const long cells = L.dims[2] - 1;
        const int z0 = int(cells * piece / pieces), z1 = int(cells * (piece + 1) / pieces);
        part = pv::ExtractPart{L, {0, 0, 0}, {0, 0, z0}, {L.dims[0] - 1, L.dims[1] - 1, z1}};
        hasCells = z1 > z0;
        pv::checkLineInput(L, o);
        if (hasCells) {
            pv::ExtractResult r = pv::extractContainerLines(file, o, z0, z1, SlabCells);
            for (const std::string& n : r.notes)
                if (piece == 0) vtkWarningMacro(<< n);
            lines = std::move(r.lines);
        }
    } catch (const std::exception& e) {
        failure = e.what();
    }
    double bad = failure.empty() ? 0 : 1, any = bad;
    if (distributed) controller->AllReduce(&bad, &any, 1, vtkCommunicator::MAX_OP);
    if (any != 0) {
        vtkErrorMacro(<< (failure.empty() ? std::string("the .pvb reader failed on another rank") : failure));
        return 0;
    }
    try {
        const pv::Lattice& L = File().info().lattice;
        if (distributed) {
            lines = pvcastJoinAcrossRanks(std::move(lines), part, hasCells, controller);
            pv::keepSwirling(lines, MinSwirl);  // whole lines now; a piece of the range has none applied
        }
        pvcastLinesToPolyData(lines, vtkPolyData::GetData(out, 0));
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
