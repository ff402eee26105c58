// pvcastLinesToPolyData: one pass over the lines filling points, cells, point arrays and per-line cell arrays.
#include "vtkPVCastLines.h"

#include "core/line_stats.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

void pvcastLinesToPolyData(const std::vector<pv::PolyLine>& lines, vtkPolyData* out) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkCellArray> polylines, verts;
    vtkNew<vtkIntArray> cls;
    vtkNew<vtkFloatArray> swirl, residual;
    cls->SetName("class");
    swirl->SetName("swirling_strength");
    residual->SetName("residual");
    bool tracked = false;
    for (const pv::PolyLine& l : lines) tracked = tracked || l.track >= 0;
    vtkNew<vtkIntArray> track;
    track->SetName("track_id");
    // VTK numbers the vertex cells before the line cells: the per-line arrays follow that order.
    std::vector<std::size_t> vertLines, polyLines;
    for (std::size_t q = 0; q < lines.size(); ++q) {
        const pv::PolyLine& l = lines[q];
        const vtkIdType base = points->GetNumberOfPoints();
        for (std::size_t i = 0; i < l.points.size(); ++i) {
            points->InsertNextPoint(l.points[i].data());
            cls->InsertNextValue(l.cls[i]);
            swirl->InsertNextValue(l.swirl[i]);
            residual->InsertNextValue(l.residual[i]);
            if (tracked) track->InsertNextValue(int(l.track));
        }
        const vtkIdType n = vtkIdType(l.points.size());
        if (n == 1) {
            verts->InsertNextCell(1, &base);
            vertLines.push_back(q);
        } else if (n >= 2) {
            polylines->InsertNextCell(n + (l.closed ? 1 : 0));
            for (vtkIdType i = 0; i < n; ++i) polylines->InsertCellPoint(base + i);
            if (l.closed) polylines->InsertCellPoint(base);
            polyLines.push_back(q);
        }
    }
    vtkNew<vtkIdTypeArray> id;
    vtkNew<vtkUnsignedCharArray> closed;
    vtkNew<vtkDoubleArray> length, share;
    id->SetName("line_id");
    closed->SetName("closed");
    length->SetName("length");
    share->SetName("coreline_share");
    for (const auto* group : {&vertLines, &polyLines})
        for (std::size_t q : *group) {
            const pv::LineMeasure m = pv::measureLine(lines[q]);
            id->InsertNextValue(vtkIdType(q));
            closed->InsertNextValue(lines[q].closed ? 1 : 0);
            length->InsertNextValue(m.length);
            share->InsertNextValue(m.coreShare);
        }
    out->SetPoints(points);
    out->SetLines(polylines);
    out->SetVerts(verts);
    out->GetPointData()->AddArray(cls);
    out->GetPointData()->AddArray(swirl);
    out->GetPointData()->AddArray(residual);
    if (tracked) out->GetPointData()->AddArray(track);
    out->GetPointData()->SetActiveScalars("class");
    out->GetCellData()->AddArray(id);
    out->GetCellData()->AddArray(closed);
    out->GetCellData()->AddArray(length);
    out->GetCellData()->AddArray(share);
}
