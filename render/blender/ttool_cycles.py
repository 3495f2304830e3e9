"""Renders a ttool Blender job with Cycles on the CPU (docs/formats/blender-job.md).

    blender -b --factory-startup --python-exit-code 2 -P ttool_cycles.py -- job.json out_dir

The job (written by ttool::render::write_blender_job) lists scenes, each with its frames. Every
frame is written as <out_dir>/<name>.exr (linear RGB, 32-bit float); a frame with "labels" also
gets <out_dir>/<name>_labels.exr (object index and depth through the pixel centres) and one
<out_dir>/<name>_full<id>.exr per listed instance id (that object alone), both multilayer EXR.
<out_dir>/cycles_log.json
records when each scene was built and each frame rendered (Unix seconds), rewritten after every
frame so a crash keeps the record of what finished. One Blender unit is one millimetre.
"""
import array
import json
import os
import sys
import time

SCRIPT_START = time.time()

import bpy  # noqa: E402  (imported after the clock starts: its import is part of start-up)
from mathutils import Matrix, Vector  # noqa: E402
from mathutils.bvhtree import BVHTree  # noqa: E402


def fail(message):
    print("ttool_cycles: " + message, file=sys.stderr)
    sys.exit(2)


def arguments():
    argv = sys.argv
    if "--" not in argv or len(argv) - argv.index("--") - 1 != 2:
        fail("usage: blender -b --python-exit-code 2 -P ttool_cycles.py -- job.json out_dir")
    job_path, out_dir = argv[argv.index("--") + 1:]
    return os.path.abspath(job_path), os.path.abspath(out_dir)


def write_json_atomic(path, value):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(value, f, indent=1)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def matrix(rows):
    return Matrix([list(r) for r in rows])


# --- meshes ---------------------------------------------------------------------------------

OBJ_CACHE = {}


def read_obj(path):
    """Our own OBJ subset (v, vn, f with v or v//vn): vertex order is kept exactly. Parsed once
    per job: the frames of a recipe share their tool's mesh file."""
    if path not in OBJ_CACHE:
        OBJ_CACHE[path] = parse_obj(path)
    return OBJ_CACHE[path]


def parse_obj(path):
    vertices, normals, faces, corner_normals = [], [], [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                _, x, y, z = line.split()
                vertices.append((float(x), float(y), float(z)))
            elif line.startswith("vn "):
                _, x, y, z = line.split()
                normals.append((float(x), float(y), float(z)))
            elif line.startswith("f "):
                corners = line.split()[1:]
                face = []
                for c in corners:
                    parts = c.split("/")
                    face.append(int(parts[0]) - 1)
                    if len(parts) == 3 and parts[2]:
                        corner_normals.append(normals[int(parts[2]) - 1])
                faces.append(face)
    return vertices, faces, corner_normals


def read_brush(path, count):
    directions = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            x, y, z = line.split()
            directions.append((float(x), float(y), float(z)))
    if len(directions) != count:
        fail("%s holds %d brush directions for %d vertices; export the job again." % (path, len(directions), count))
    return directions


def make_mesh(name, obj_path, brush_path, smooth):
    vertices, faces, corner_normals = read_obj(obj_path)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], faces)
    mesh.update()
    if smooth and corner_normals:
        # Blender creates the face corners (loops) in the order of each face's vertices, as the
        # OBJ lists them, so the renderer's corner normals apply one for one.
        mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
        mesh.use_auto_smooth = True
        mesh.normals_split_custom_set(corner_normals)
    brush = read_brush(brush_path, len(vertices))
    attribute = mesh.attributes.new(name="ttool_brush", type="FLOAT_VECTOR", domain="POINT")
    attribute.data.foreach_set("vector", [c for d in brush for c in d])
    return mesh


# --- materials ------------------------------------------------------------------------------

def texture_coordinates(nodes, links, texture):
    """u = (p - origin)·u_axis / |u_axis|², v likewise, in object coordinates (mm); our v = 0 is
    the image's top row, Blender's its bottom row."""
    coords = nodes.new("ShaderNodeTexCoord")
    origin = texture["origin_mm"]
    offset = nodes.new("ShaderNodeVectorMath")
    offset.operation = "SUBTRACT"
    offset.inputs[1].default_value = origin
    links.new(coords.outputs["Object"], offset.inputs[0])
    uv = []
    for key in ("u_axis_mm", "v_axis_mm"):
        axis = texture[key]
        length2 = sum(a * a for a in axis)
        dot = nodes.new("ShaderNodeVectorMath")
        dot.operation = "DOT_PRODUCT"
        dot.inputs[1].default_value = [a / length2 for a in axis]
        links.new(offset.outputs["Vector"], dot.inputs[0])
        uv.append(dot)
    flip = nodes.new("ShaderNodeMath")
    flip.operation = "SUBTRACT"
    flip.inputs[0].default_value = 1.0
    links.new(uv[1].outputs["Value"], flip.inputs[1])
    combine = nodes.new("ShaderNodeCombineXYZ")
    links.new(uv[0].outputs["Value"], combine.inputs["X"])
    links.new(flip.outputs["Value"], combine.inputs["Y"])
    image = nodes.new("ShaderNodeTexImage")
    image.image = bpy.data.images.load(texture["path"], check_existing=True)
    image.extension = "REPEAT"
    image.interpolation = "Linear"
    links.new(combine.outputs["Vector"], image.inputs["Vector"])
    return image.outputs["Color"]


def make_material(name, desc):
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    links = material.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    output.target = "CYCLES"
    shader = desc["shader"]
    if shader == "emission":
        emission = nodes.new("ShaderNodeEmission")
        emission.inputs["Color"].default_value = list(desc["color"]) + [1.0]
        emission.inputs["Strength"].default_value = 1.0
        surface = emission.outputs["Emission"]
        if not desc["two_sided"]:
            # One-sided like ours: the back face emits nothing (and, like ours, reflects nothing).
            geometry = nodes.new("ShaderNodeNewGeometry")
            black = nodes.new("ShaderNodeEmission")
            black.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
            black.inputs["Strength"].default_value = 0.0
            mix = nodes.new("ShaderNodeMixShader")
            links.new(geometry.outputs["Backfacing"], mix.inputs["Fac"])
            links.new(emission.outputs["Emission"], mix.inputs[1])
            links.new(black.outputs["Emission"], mix.inputs[2])
            surface = mix.outputs["Shader"]
        links.new(surface, output.inputs["Surface"])
        material.cycles.sample_as_light = True
        return material
    if shader == "diffuse":
        bsdf = nodes.new("ShaderNodeBsdfDiffuse")
        bsdf.inputs["Roughness"].default_value = 0.0  # Lambert
        bsdf.inputs["Color"].default_value = list(desc["base_color"]) + [1.0]
        colour_input = bsdf.inputs["Color"]
        links.new(bsdf.outputs["BSDF"], output.inputs["Surface"])
    elif shader == "principled":
        bsdf = nodes.new("ShaderNodeBsdfPrincipled")
        bsdf.distribution = "GGX"  # single scattering, as ours
        bsdf.inputs["Base Color"].default_value = list(desc["base_color"]) + [1.0]
        bsdf.inputs["Metallic"].default_value = desc["metallic"]
        bsdf.inputs["Specular"].default_value = desc["specular"]
        bsdf.inputs["Specular Tint"].default_value = 0.0
        bsdf.inputs["Roughness"].default_value = desc["roughness"]
        bsdf.inputs["Sheen"].default_value = 0.0
        bsdf.inputs["Clearcoat"].default_value = 0.0
        if desc.get("anisotropic", 0.0) > 0.0:
            bsdf.inputs["Anisotropic"].default_value = desc["anisotropic"]
            bsdf.inputs["Anisotropic Rotation"].default_value = desc["anisotropic_rotation"]
            if desc.get("tangent") == "brush":
                attribute = nodes.new("ShaderNodeAttribute")
                attribute.attribute_type = "GEOMETRY"
                attribute.attribute_name = "ttool_brush"
                to_world = nodes.new("ShaderNodeVectorTransform")
                to_world.vector_type = "VECTOR"
                to_world.convert_from = "OBJECT"
                to_world.convert_to = "WORLD"
                links.new(attribute.outputs["Vector"], to_world.inputs["Vector"])
                links.new(to_world.outputs["Vector"], bsdf.inputs["Tangent"])
        colour_input = bsdf.inputs["Base Color"]
        links.new(bsdf.outputs["BSDF"], output.inputs["Surface"])
    else:
        fail("material %s has the unknown shader '%s'; export the job with this ttool's write_blender_job." %
             (name, shader))
    if "base_color_texture" in desc:
        links.new(texture_coordinates(nodes, links, desc["base_color_texture"]), colour_input)
    return material


# --- world, camera, render settings ----------------------------------------------------------

def make_world(desc):
    world = bpy.data.worlds.new("ttool_environment")
    world.use_nodes = True
    nodes = world.node_tree.nodes
    links = world.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputWorld")
    coords = nodes.new("ShaderNodeTexCoord")
    # The environment texture reads directions in the map's frame: env_from_world · d.
    mapping = nodes.new("ShaderNodeMapping")
    mapping.vector_type = "VECTOR"
    mapping.inputs["Rotation"].default_value = matrix(desc["env_from_world"]).to_euler("XYZ")
    links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
    texture = nodes.new("ShaderNodeTexEnvironment")
    texture.image = bpy.data.images.load(desc["map"], check_existing=True)
    texture.projection = "EQUIRECTANGULAR"
    texture.interpolation = "Linear"
    links.new(mapping.outputs["Vector"], texture.inputs["Vector"])
    background = nodes.new("ShaderNodeBackground")
    background.inputs["Strength"].default_value = desc["intensity"]
    links.new(texture.outputs["Color"], background.inputs["Color"])
    surface = background.outputs["Background"]
    if not desc["visible_to_camera"]:
        light_path = nodes.new("ShaderNodeLightPath")
        black = nodes.new("ShaderNodeBackground")
        black.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
        mix = nodes.new("ShaderNodeMixShader")
        links.new(light_path.outputs["Is Camera Ray"], mix.inputs["Fac"])
        links.new(surface, mix.inputs[1])
        links.new(black.outputs["Background"], mix.inputs[2])
        surface = mix.outputs["Shader"]
    links.new(surface, output.inputs["Surface"])
    world.cycles.sampling_method = "MANUAL"
    world.cycles.sample_map_resolution = max(texture.image.size[0], 64)
    return world


def configure_render(scene, integrator, threads):
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.use_animated_seed = False
    bounces = integrator["max_bounces"]
    c.max_bounces = bounces
    c.diffuse_bounces = bounces
    c.glossy_bounces = bounces
    c.transmission_bounces = bounces
    c.transparent_max_bounces = bounces
    c.volume_bounces = 0
    c.sample_clamp_direct = integrator["clamp_direct"]
    c.sample_clamp_indirect = integrator["clamp_indirect"]
    c.blur_glossy = 0.0  # "Filter Glossy" blurs glossy paths; ours does not
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.pixel_filter_type = "BOX"  # one sample uniform over its pixel, as ours
    c.filter_width = 1.0
    c.film_exposure = 1.0
    scene.render.film_transparent = False
    scene.render.use_persistent_data = True  # keep the BVH between the frames of a scene
    scene.render.threads_mode = "FIXED" if threads > 0 else "AUTO"
    if threads > 0:
        scene.render.threads = threads
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.render.resolution_percentage = 100
    settings = scene.render.image_settings
    settings.file_format = "OPEN_EXR"
    settings.color_mode = "RGB"
    settings.color_depth = "32"
    settings.exr_codec = "ZIP"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0


def place_camera(scene, camera_object, desc):
    data = camera_object.data
    data.type = "PERSP"
    data.sensor_fit = "HORIZONTAL"
    data.sensor_width = desc["sensor_width_mm"]
    data.lens = desc["lens_mm"]
    data.shift_x = desc["shift_x"]
    data.shift_y = desc["shift_y"]
    data.clip_start = 1.0
    data.clip_end = 1.0e7
    camera_object.matrix_world = matrix(desc["matrix_world"])
    scene.render.resolution_x = desc["width"]
    scene.render.resolution_y = desc["height"]
    scene.render.pixel_aspect_x = desc["pixel_aspect_x"]
    scene.render.pixel_aspect_y = desc["pixel_aspect_y"]


def render_multilayer(scene, path):
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    if not os.path.exists(path):
        fail("Cycles wrote no label image %s." % path)


RAYS_CACHE = {}


def read_rays(path, count):
    if path not in RAYS_CACHE:
        rays = array.array("f")
        with open(path, "rb") as f:
            rays.frombytes(f.read())
        if sys.byteorder != "little":
            rays.byteswap()
        if len(rays) != 3 * count:
            fail("%s holds %d floats, not %d; export the job again." % (path, len(rays), 3 * count))
        RAYS_CACHE[path] = rays
    return RAYS_CACHE[path]


def world_triangles(objects):
    """Every mesh object's triangles in world coordinates (mm), and the pass index of each."""
    vertices, polygons, owners = [], [], []
    for o in objects:
        m = o.matrix_world
        offset = len(vertices)
        vertices.extend(m @ v.co for v in o.data.vertices)
        for p in o.data.polygons:
            polygons.append([offset + i for i in p.vertices])
            owners.append(o.pass_index)
    return vertices, polygons, owners


def write_floats(path, values):
    tmp = path + ".tmp"
    data = array.array("f", values)
    if sys.byteorder != "little":
        data.byteswap()
    with open(tmp, "wb") as f:
        data.tofile(f)
    os.replace(tmp, path)


def cast_labels(scene, frame, out_dir):
    """A distorted camera's labels, exactly along its pixel-centre rays (computed by ttool's
    camera model): Blender's BVH ray cast, the nearest hit of any mesh for the object index and
    depth, of the one object for its full silhouette."""
    labels = frame["labels"]
    width, height = labels["width"], labels["height"]
    rays = read_rays(labels["rays"], width * height)
    world_from_camera = matrix(labels["world_from_camera"])
    origin = world_from_camera.to_translation()
    rotation = world_from_camera.to_3x3()
    meshes = [o for o in scene.collection.objects if o.type == "MESH"]
    vertices, polygons, owners = world_triangles(meshes)
    everything = BVHTree.FromPolygons(vertices, polygons, all_triangles=True)
    directions = []
    for i in range(width * height):
        d = Vector((rays[3 * i], rays[3 * i + 1], rays[3 * i + 2]))
        directions.append((rotation @ d, d.z) if d.length_squared > 0.0 else None)
    out = []
    for d in directions:
        hit = everything.ray_cast(origin, d[0]) if d else (None, None, None, None)
        if hit[0] is None:
            out.extend((0.0, 0.0))
        else:
            out.extend((float(owners[hit[2]]), hit[3] * d[1]))
    write_floats(os.path.join(out_dir, frame["name"] + "_labels.f32"), out)
    for instance_id in labels["full_mask_ids"]:
        v, p, _ = world_triangles([o for o in meshes if o.pass_index == instance_id])
        tree = BVHTree.FromPolygons(v, p, all_triangles=True)
        full = [1.0 if d and tree.ray_cast(origin, d[0])[0] is not None else 0.0 for d in directions]
        write_floats(os.path.join(out_dir, "%s_full%d.f32" % (frame["name"], instance_id)), full)


def render_labels(scene, camera_object, frame, out_dir):
    """The object index and depth of the ray through each pixel centre: one sample, a box filter
    of 0.01 pixel (Cycles' smallest) and no bounces, so a pixel is labelled by the surface its
    centre sees, as ours. Then each labelled object's full silhouette, with every other object
    hidden from camera rays."""
    labels = frame["labels"]
    if "rays" in labels:
        cast_labels(scene, frame, out_dir)
        return
    c = scene.cycles
    settings = scene.render.image_settings
    saved = (c.samples, c.max_bounces, c.filter_width, settings.file_format, settings.color_mode)
    c.samples = 1
    c.max_bounces = 0
    c.filter_width = 0.01
    settings.file_format = "OPEN_EXR_MULTILAYER"
    settings.color_mode = "RGB"
    place_camera(scene, camera_object, labels["camera"])
    render_multilayer(scene, os.path.join(out_dir, frame["name"] + "_labels.exr"))
    meshes = [o for o in scene.collection.objects if o.type == "MESH"]
    for instance_id in labels["full_mask_ids"]:
        for o in meshes:
            o.visible_camera = o.pass_index == instance_id
        render_multilayer(scene, os.path.join(out_dir, "%s_full%d.exr" % (frame["name"], instance_id)))
    for o in meshes:
        o.visible_camera = True
    c.samples, c.max_bounces, c.filter_width, settings.file_format, settings.color_mode = saved


def build_scene(desc, job_dir, threads, index):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.unit_settings.system = "METRIC"
    scene.unit_settings.scale_length = 0.001  # one unit is a millimetre
    configure_render(scene, desc["integrator"], threads)
    view_layer = scene.view_layers[0]
    view_layer.use_pass_object_index = True
    view_layer.use_pass_z = True
    scene.world = make_world(desc["environment"])
    for i, obj in enumerate(desc["objects"]):
        name = "s%d_%s" % (index, obj["name"])
        mesh = make_mesh(name, os.path.join(job_dir, obj["mesh"]), os.path.join(job_dir, obj["brush"]),
                         obj["smooth"])
        mesh.materials.append(make_material(name, obj["material"]))
        blender_object = bpy.data.objects.new(name, mesh)
        blender_object.matrix_world = matrix(obj["world_from_model"])
        blender_object.pass_index = obj["instance_id"]
        scene.collection.objects.link(blender_object)
    camera_object = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera_object)
    scene.camera = camera_object
    return scene, camera_object


def main():
    job_path, out_dir = arguments()
    with open(job_path) as f:
        job = json.load(f)
    if job.get("format") != "ttool-blender-job" or job.get("version") != 1:
        fail("%s is not a version-1 ttool Blender job; write it with ttool::render::write_blender_job." % job_path)
    job_dir = os.path.dirname(job_path)
    os.makedirs(out_dir, exist_ok=True)
    log_path = os.path.join(out_dir, "cycles_log.json")
    log = {"script_start": SCRIPT_START, "blender": bpy.app.version_string, "scenes": [], "frames": []}
    for s, scene_desc in enumerate(job["scenes"]):
        start = time.time()
        scene, camera_object = build_scene(scene_desc, job_dir, job.get("threads", 0), s)
        log["scenes"].append({"start": start, "end": time.time()})
        for frame in scene_desc["frames"]:
            place_camera(scene, camera_object, frame["camera"])
            scene.cycles.samples = frame["samples"]
            scene.cycles.seed = frame["seed"] % (2 ** 31)
            path = os.path.join(out_dir, frame["name"] + ".exr")
            scene.render.filepath = path
            start, cpu_start = time.time(), time.process_time()
            bpy.ops.render.render(write_still=True)
            end, cpu_end = time.time(), time.process_time()
            if not os.path.exists(path):
                fail("Cycles wrote no image for frame '%s' (%s)." % (frame["name"], path))
            if "labels" in frame:
                render_labels(scene, camera_object, frame, out_dir)
            log["frames"].append({"name": frame["name"], "scene": s, "start": start, "end": end,
                                  "cpu_seconds": cpu_end - cpu_start})
            write_json_atomic(log_path, log)
    write_json_atomic(log_path, log)


main()
