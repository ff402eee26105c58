// The choices of PVLines' W: "a", "b", "Da" (time-varying input), then the input's 3-component point arrays.
#pragma once
#include "PVCastFiltersModule.h"
#include "vtkSMStringListDomain.h"

// A string list of the derived choices, the acceleration "a" (the default), the jerk "b" and, when the input has
// two time steps or more, the material acceleration "Da", followed by the names of the input's point arrays with 3 components (a second field w on the same lattice), refreshed whenever
// the Input property or its data changes. Used in PVCast.xml as <PVCastWDomain> with a required property
// function="Input".
class PVCASTFILTERS_EXPORT vtkSMPVCastWDomain : public vtkSMStringListDomain {
public:
    static vtkSMPVCastWDomain* New();
    vtkTypeMacro(vtkSMPVCastWDomain, vtkSMStringListDomain);
    void Update(vtkSMProperty* prop) override;
    int SetDefaultValues(vtkSMProperty* prop, bool useUnchecked) override;

protected:
    vtkSMPVCastWDomain() = default;
    ~vtkSMPVCastWDomain() override = default;

private:
    vtkSMPVCastWDomain(const vtkSMPVCastWDomain&) = delete;
    void operator=(const vtkSMPVCastWDomain&) = delete;
};
