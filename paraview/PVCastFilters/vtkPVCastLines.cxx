// pvcastLinesToPolyData: one pass over the lines filling points, cells and point arrays.
#include "vtkPVCastLines.h"

#include "vtkCellArray.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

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
    for (const pv::PolyLine& l : lines) {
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
        } else if (n >= 2) {
            polylines->InsertNextCell(n + (l.closed ? 1 : 0));
            for (vtkIdType i = 0; i < n; ++i) polylines->InsertCellPoint(base + i);
            if (l.closed) polylines->InsertCellPoint(base);
        }
    }
    out->SetPoints(points);
    out->SetLines(polylines);
    out->SetVerts(verts);
    out->GetPointData()->AddArray(cls);
    out->GetPointData()->AddArray(swirl);
    out->GetPointData()->AddArray(residual);
    if (tracked) out->GetPointData()->AddArray(track);
    out->GetPointData()->SetActiveScalars("class");
}
