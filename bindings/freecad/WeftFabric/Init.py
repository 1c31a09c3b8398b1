# WeftFabric: FreeCAD runs this file at start-up, with this folder on sys.path, both in the
# GUI and in freecadcmd. Nothing is loaded here: `import weft_fabric` (headless) or the GUI
# command (InitGui.py) loads weft and libweft when first used.
