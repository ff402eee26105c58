<ServerManagerConfiguration>
  <!-- pvcast's proxies: the PVLines filter on image data and the .pvb container reader. -->
  <ProxyGroup name="filters">
    <SourceProxy name="PVLines" class="vtkPVLinesFilter" label="PVLines">
      <Documentation short_help="Parallel-vectors lines (vortex corelines, bifurcation lines) of a vector field.">
        The lines where v x w = 0, extracted as `pvcast extract` does (subdivision of the face patches, the strength
        criterion, min swirl), with w the acceleration (a), the jerk (b) or a second point array. Point arrays: class
        (1 = vortex coreline, 0 = bifurcation line; a categorical colour map), swirling_strength, residual. Cell
        arrays, one value per line: line_id, closed, length, coreline_share. Distributed over MPI ranks with ghost
        node planes; lines crossing ranks are joined, so every rank count gives the serial lines.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="3"/>
      </InputProperty>
      <StringVectorProperty name="Vectors" command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="0 0 0 0 2" label="Vectors">
        <ArrayListDomain name="array_list" attribute_type="Vectors" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The velocity field v (3 components per point).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="W" command="SetW" number_of_elements="1" default_values="a">
        <PVCastWDomain name="w_choices">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </PVCastWDomain>
        <Documentation>"a" (acceleration Jv), "b" (jerk (grad a) v), "Da" (the material acceleration dv/dt + Jv of
        time-varying input: the neighbouring time steps are requested upstream), "liutex" (the Liutex core lines: the
        Liutex vector R takes v's place, R || grad |R|; with MinStrength 0, as |grad R| vanishes on its cores) or a
        second point array (3 components).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="Observer" command="SetObserver" number_of_elements="1" default_values="none">
        <StringListDomain name="list">
          <String value="none"/>
          <String value="optimal"/>
        </StringListDomain>
        <Documentation>Whose vortex cores (pvcast --observer): none (the frame the data is given in) or optimal
        (objective cores: per point the rigid observer that makes the flow most steady over ObserverRadius, whose v
        and material acceleration take v's and w's place). Needs time-varying input (the neighbouring time steps are
        requested upstream, as for Da) and W = a or Da; runs on one rank.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ObserverRadius" command="SetObserverRadius" number_of_elements="1" default_values="2">
        <IntRangeDomain name="range" min="1" max="64"/>
        <Documentation>Observer optimal: the neighbourhood the observer makes steady, a cube of 2R + 1 points a side
        (pvcast --observer-radius, in voxels).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1" default_values="1e-05">
        <DoubleRangeDomain name="range" min="1e-07"/>
        <Documentation>Relative residual |v x w| / (rms|v| rms|w|) at which subdivision stops; at least 1e-7, float32's
        resolution.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinSwirl" command="SetMinSwirl" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Drop points with a smaller swirling strength (lines are cut there).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinStrength" command="SetMinStrength" number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The strength criterion (pvcast --min-strength): keep lines only where |J| >= S rms|v| / L, L
        the domain's largest extent, which removes those of nearly uniform flow; no units; 0 keeps every line.</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="Reconstruction" command="SetReconstruction" number_of_elements="1" default_values="cubic">
        <StringListDomain name="list">
          <String value="linear"/>
          <String value="cubic"/>
        </StringListDomain>
        <Documentation>What the points are placed and classified on (pvcast --reconstruction): cubic, the tricubic
        Catmull-Rom reconstruction (C1 across cell faces), or linear, the trilinear interpolant.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="MaskArray" command="SetMaskArray" number_of_elements="1" default_values="">
        <Documentation>A point array whose zero points are no fluid (--mask-array); empty: the input's vtkGhostType
        (hidden points) or vtkValidPointMask where it has one. Points that are no fluid are left out.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="NanAsSolid" command="SetNanAsSolid" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Take points holding NaN or Inf as no fluid (--nan-as-solid) instead of refusing the input.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Flow"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="sources">
    <SourceProxy name="PVBReader" class="vtkPVBReader" label="PVB Reader">
      <Documentation short_help="Reads the PV lines and the domain outline of a pvcast .pvb container or series.">
        Extracts the container's lines slab by slab from its bricks (the dense grid is never built); output 0 holds
        the lines, output 1 the outline of the domain. A series index (pvcast convert --series) gives one step per
        time step of the animation; its lines carry a track_id that follows each line from step to step.
      </Documentation>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1" animateable="0">
        <FileListDomain name="files"/>
        <Documentation>The .pvb file.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="Tolerance" command="SetTolerance" number_of_elements="1" default_values="1e-05">
        <DoubleRangeDomain name="range" min="1e-07"/>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinSwirl" command="SetMinSwirl" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinStrength" command="SetMinStrength" number_of_elements="1" default_values="-1">
        <Documentation>The strength criterion; -1 (below 0): the one the container records (a lower one finds no more
        lines than it: the container's mask holds none).</Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="Reconstruction" command="SetReconstruction" number_of_elements="1" default_values="cubic">
        <StringListDomain name="list">
          <String value="linear"/>
          <String value="cubic"/>
        </StringListDomain>
      </StringVectorProperty>
      <IntVectorProperty name="SlabCells" command="SetSlabCells" number_of_elements="1" default_values="32">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Cell layers extracted at once (memory grows with it).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" repeatable="1" information_only="1">
        <TimeStepsInformationHelper/>
        <Documentation>A series' stored times (the animation's time steps).</Documentation>
      </DoubleVectorProperty>
      <OutputPort name="Lines" index="0"/>
      <OutputPort name="Outline" index="1"/>
      <Hints>
        <ReaderFactory extensions="pvb" file_description="pvcast container"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
