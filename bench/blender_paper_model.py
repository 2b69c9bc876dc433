# Blender's "Export Paper Model" add-on, run headless on one OBJ (millimetres), timed.
#
#   blender -b --factory-startup --python bench/blender_paper_model.py -- IN.obj OUT.svg STATS.json
#
# Writes STATS.json: export seconds (the operator alone, not Blender's start-up or the OBJ
# import), islands, pages, and every face and tab polygon on its page in mm, so the same overlap
# check can be run on Blender's nets and on tactile's (bench/papercraft_peers.py).
import bpy, addon_utils, json, sys, time

args = sys.argv[sys.argv.index("--") + 1:]
src, out_svg, out_json = args[0], args[1], args[2]

addon_utils.enable("io_export_paper_model", default_set=True)
import io_export_paper_model as pm

for o in list(bpy.data.objects):  # the factory scene's cube, camera and light
    bpy.data.objects.remove(o, do_unlink=True)
sce = bpy.context.scene
sce.unit_settings.system = 'METRIC'
sce.unit_settings.scale_length = 0.001  # one Blender unit is one millimetre
if hasattr(bpy.ops.wm, "obj_import"):
    bpy.ops.wm.obj_import(filepath=src)
else:
    bpy.ops.import_scene.obj(filepath=src)
ob = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = ob
ob.select_set(True)
sce.paper_model.limit_by_page = True
sce.paper_model.use_auto_scale = False
sce.paper_model.scale = 1

captured = {}
original_save = pm.Unfolder.save


def save(self, properties):
    original_save(self, properties)
    captured["mesh"] = self.mesh


pm.Unfolder.save = save

t0 = time.perf_counter()
result = bpy.ops.export_mesh.paper_model(
    filepath=out_svg,
    file_format='SVG',
    page_size_preset='A4',
    output_margin=0.010,
    do_create_stickers=True,
    do_create_numbers=True,
    sticker_width=0.005,
    scale=1,
)
seconds = time.perf_counter() - t0

mesh = captured["mesh"]
pieces = []
for page_index, page in enumerate(mesh.pages):
    for island in page.islands:
        for uvface in island.faces.values():
            pts = [[(v.co.x + island.pos.x) * 1000, (v.co.y + island.pos.y) * 1000]
                   for v in uvface.vertices.values()]
            pieces.append({"page": page_index, "kind": "face", "polygon": pts})
        for marker in island.markers:
            if isinstance(marker, pm.Sticker):
                pts = [[(p.x + island.pos.x) * 1000, (p.y + island.pos.y) * 1000] for p in marker.points]
                pieces.append({"page": page_index, "kind": "tab", "polygon": pts})
json.dump({
    "result": list(result),
    "seconds": seconds,
    "faces": len(ob.data.polygons),
    "islands": len(mesh.islands),
    "pages": len(mesh.pages),
    "pieces": pieces,
}, open(out_json, "w"))
print(f"blender paper model: {seconds:.2f} s, {len(mesh.islands)} islands, {len(mesh.pages)} pages")
