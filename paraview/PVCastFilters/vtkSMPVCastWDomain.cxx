// vtkSMPVCastWDomain: "a", "b", "liutex", "Da" for time-varying input and the input's vector point arrays; and, once per process that loads the plugin,
// the categorical colour map ParaView gives the `class` array.
#include "vtkSMPVCastWDomain.h"

#include <string>
#include <vector>

#include "vtkDataObject.h"
#include "vtkObjectFactory.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMInputProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMSettings.h"
#include "vtkSMSourceProxy.h"

vtkStandardNewMacro(vtkSMPVCastWDomain);

void vtkSMPVCastWDomain::Update(vtkSMProperty*) {
    std::vector<std::string> choices{"a", "b", "liutex"};
    auto* input = vtkSMInputProperty::SafeDownCast(GetRequiredProperty("Input"));
    const bool unchecked = input && input->GetNumberOfUncheckedProxies() > 0;
    auto* source = input ? vtkSMSourceProxy::SafeDownCast(unchecked ? input->GetUncheckedProxy(0)
                                                         : input->GetNumberOfProxies() ? input->GetProxy(0) : nullptr)
                         : nullptr;
    if (source) {
        const unsigned int port = unchecked ? input->GetUncheckedOutputPortForConnection(0) : input->GetOutputPortForConnection(0);
        if (vtkPVDataInformation* info = source->GetDataInformation(port)) {
            if (info->GetNumberOfTimeSteps() >= 2) choices.emplace_back("Da");  // dv/dt needs neighbouring steps
            vtkPVDataSetAttributesInformation* points = info->GetAttributeInformation(vtkDataObject::POINT);
            for (int i = 0; points && i < points->GetNumberOfArrays(); ++i) {
                vtkPVArrayInformation* a = points->GetArrayInformation(i);
                if (a && a->GetName() && a->GetNumberOfComponents() == 3) choices.emplace_back(a->GetName());
            }
        }
    }
    SetStrings(choices);
}

int vtkSMPVCastWDomain::SetDefaultValues(vtkSMProperty* prop, bool useUnchecked) {
    vtkSMPropertyHelper helper(prop);
    helper.SetUseUnchecked(useUnchecked);
    helper.Set("a");
    return 1;
}

namespace {

// ParaView looks up an array's colour map under .array_lookup_tables.<array name>.PVLookupTable of its settings
// when it first colours by that array. The class of PVLines and the .pvb reader is categorical: 0 a bifurcation line, 1 a vortex
// coreline, in the colours pvcast's renderer gives them (shaders/pv_raycast.h). Priority 0: below every settings
// file of the user's.
const char* kClassColourMap = R"({
  "array_lookup_tables": {
    "class": {
      "PVLookupTable": {
        "IndexedLookup": 1,
        "Annotations": ["0", "bifurcation line", "1", "vortex coreline"],
        "IndexedColors": [0.95, 0.8, 0.1, 0.15, 0.75, 0.2]
      }
    }
  }
})";

[[maybe_unused]] const bool kClassColourMapAdded = vtkSMSettings::GetInstance()->AddCollectionFromString(kClassColourMap, 0.0);

}  // namespace
