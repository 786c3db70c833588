"""What the picture scripts of Documentation/Scripts share: the plugin of a build loaded into
ParaView, the paths, a white 900x600 view, scalar bars in black, the colours of Quality, the
gear's camera, the save. Imported by render_pictures.py, render_ranks.py,
render_high_order.py and render_propeller_p2.py (run with pvpython or pvbatch)."""
import os
import sys

from paraview import simple

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, "Data")
OUT = os.path.join(ROOT, "Documentation", "pictures")
SIZE = [900, 600]


def load_plugin():
    """Loads the plugin of the build named by the first argument (default build/)."""
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build")
    simple.LoadPlugin(os.path.join(build, "lib", "paraview-plugins", "HierarchicalCADSmoother",
                                   "HierarchicalCADSmoother.so"), remote=False)


def new_view():
    view = simple.CreateView("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    return view


def show_scalar_bar(display, lut, view, title):
    display.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]


def add_title(view, title):
    """The title in black in the view's upper left corner."""
    label = simple.Show(simple.Text(Text=title), view)
    label.Color = [0, 0, 0]
    label.FontSize = 14
    label.WindowLocation = "Upper Left Corner"


def colour_by_quality(display, view):
    """Cells coloured by the Quality array, 0 (inverted) dark red to 1 (ideal) blue, no NaN in
    sight (grey), with its scalar bar."""
    simple.ColorBy(display, ("CELLS", "Quality"))
    lut = simple.GetColorTransferFunction("Quality")
    lut.ApplyPreset("Spectral_lowBlue", False)
    lut.InvertTransferFunction()
    lut.RescaleTransferFunction(0.0, 1.0)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.NanColor = [0.6, 0.6, 0.6]
    show_scalar_bar(display, lut, view, "Quality")


def gear_camera(view):
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(35)
    camera.Azimuth(20)
    view.ResetCamera()


def save(view, name):
    """Documentation/pictures/<name>, then the view is deleted."""
    simple.SaveScreenshot(os.path.join(OUT, name), view, ImageResolution=SIZE)
    simple.Delete(view)
