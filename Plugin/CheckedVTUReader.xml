<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="CheckedVTUReader"
                 class="vtkCheckedXMLUnstructuredGridReader"
                 label="Checked VTU Reader">
      <Documentation
        long_help="Reads a .vtu file with VTK's reader after a structural check of its header."
        short_help="VTK XML unstructured grid, checked before it is parsed.">
        Reads a VTK XML unstructured grid (.vtu) with VTK's own reader, after the check hcsmooth
        makes: a header that VTK 9.2's reader would crash, hang or abort on (a non-numeric array
        type, NumberOfComponents outside [1, 65536], counts or compression headers larger than
        the file can hold, a FIFO instead of a file) fails the read with a message naming the
        element and line, and the ParaView session goes on. Files that pass are read exactly as
        the XML Unstructured Grid Reader reads them. Use it for files from untrusted sources.
      </Documentation>

      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            animateable="0" panel_visibility="never">
        <FileListDomain name="files"/>
        <Documentation>The .vtu file.</Documentation>
      </StringVectorProperty>

      <Hints>
        <DefaultFileNameProperty name="FileName"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
