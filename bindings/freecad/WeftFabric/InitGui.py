# WeftFabric GUI: the command WeftFabric_Flatten (task panel with the settings) and a small
# workbench holding it. FreeCAD execs this file without __file__; weft_fabric knows its folder.
import FreeCADGui as Gui


class WeftFabricWorkbench(Gui.Workbench):
    MenuText = "Weft Fabric"
    ToolTip = "Flatten faces as woven fabric (Chebyshev nets) with weft"

    def __init__(self):
        import weft_fabric

        self.__class__.Icon = weft_fabric.ICON

    def Initialize(self):
        self.appendToolbar("Weft Fabric", ["WeftFabric_Flatten"])
        self.appendMenu("Weft Fabric", ["WeftFabric_Flatten"])

    def GetClassName(self):
        return "Gui::PythonWorkbench"


def _register():
    import weft_fabric

    Gui.addCommand("WeftFabric_Flatten", weft_fabric.FlattenCommand())


_register()
Gui.addWorkbench(WeftFabricWorkbench())
