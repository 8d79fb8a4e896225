# syn/asic/layout_png.py — KLayout batch script (klayout -b -r): draws a layout file (the
# flow's GDS) with every layer and the whole hierarchy expanded, on a white background, and
# saves it as a PNG. Variables (klayout -rd name=value): gds, png, width, height.
import pya

view = pya.LayoutView()
view.load_layout(gds, True)
view.max_hier()
view.set_config("background-color", "#ffffff")
view.set_config("grid-visible", "false")
view.set_config("text-visible", "false")
view.zoom_fit()
view.save_image(png, int(width), int(height))
