//! Mitsuba shapes and BSDFs → prism objects and materials.
//!
//! Shapes: `sphere` (`center`, `radius`, `to_world`: Mitsuba's to_world · translate(center) ·
//! scale(radius); uniform scale only), `rectangle` ([−1, 1]² in z = 0, normal +z), `disk` (unit
//! disk in z = 0), `cube` ([−1, 1]³), `obj` and `ply` (`filename`); all with `to_world` and
//! `flip_normals`. A shape without a BSDF gets Mitsuba's default, `diffuse` with reflectance 0.5.
//!
//! BSDFs: see [`super::bsdfs`].

use std::collections::HashMap;

use glam::{DMat4, DVec3};

use super::bsdfs;
use super::build::Notes;
use super::props::Obj;
use super::xml::Doc;
use crate::error::InputError;
use crate::scene::{Material, MeshNormals, Object, ShapeDesc};

/// Materials built so far, one per BSDF element (shared by every `<ref>` to it).
#[derive(Default)]
pub struct Materials {
    /// The materials, in the order their BSDFs were first used.
    pub list: Vec<Material>,
    by_node: HashMap<usize, usize>,
    default_diffuse: Option<usize>,
}

impl Materials {
    /// The material of the `<bsdf>` element `idx`, building it on first use.
    pub fn get(
        &mut self,
        doc: &Doc,
        idx: usize,
        notes: &mut Notes,
        tables: &mut Vec<String>,
    ) -> Result<usize, InputError> {
        if let Some(&m) = self.by_node.get(&idx) {
            return Ok(m);
        }
        let mat = bsdfs::material(doc, idx, notes, tables)?;
        self.list.push(mat);
        self.by_node.insert(idx, self.list.len() - 1);
        Ok(self.list.len() - 1)
    }

    /// Mitsuba's default BSDF: `diffuse`, reflectance 0.5.
    fn default_diffuse(&mut self) -> Result<usize, InputError> {
        if let Some(m) = self.default_diffuse {
            return Ok(m);
        }
        self.list.push(bsdfs::default_diffuse()?);
        self.default_diffuse = Some(self.list.len() - 1);
        Ok(self.list.len() - 1)
    }
}

const IGNORE_SHAPE: &[&str] = &["silhouette_sampling_weight", "flip_tex_coords", "mesh_attributes"];

/// What a `<shape>` becomes: an object, or (with an `area` emitter inside) an area light.
#[derive(Debug)]
pub enum ShapeOut {
    /// A surface of the scene.
    Object(Object),
    /// An area light (its BSDF is not rendered: prism's emitters only emit).
    Light(crate::scene::Light),
}

/// One `<shape>`.
pub fn shape(
    doc: &Doc,
    idx: usize,
    mats: &mut Materials,
    notes: &mut Notes,
    tables: &mut Vec<String>,
) -> Result<ShapeOut, InputError> {
    let mut o = Obj::new(doc, idx);
    let to_world = o.transform_opt("to_world")?.unwrap_or(DMat4::IDENTITY);
    if !to_world.is_finite() || to_world.determinant().abs() < 1e-300 {
        return Err(o.err("`to_world` is singular"));
    }
    let flip_normals = o.bool("flip_normals", false)?;
    o.ignore(IGNORE_SHAPE);
    let shape = match o.plugin() {
        "sphere" => sphere(&mut o, to_world)?,
        "rectangle" => ShapeDesc::Rectangle,
        "disk" => ShapeDesc::Disk,
        "cube" => ShapeDesc::Cube,
        "obj" | "ply" => mesh_file(&mut o, notes)?,
        other => {
            return Err(o
                .err(format!("shape `{other}` is not supported"))
                .with_hint("prism reads sphere, rectangle, disk, cube, obj and ply"));
        }
    };
    if let Some((_, e)) = o.children("emitter").first().copied() {
        o.children("bsdf");
        let what = o.what();
        o.finish()?;
        let light = super::emitters::area(doc, e, &what, &shape, to_world, flip_normals)?;
        return Ok(ShapeOut::Light(light));
    }
    let bsdfs = o.children("bsdf");
    let material = match bsdfs.as_slice() {
        [] => mats.default_diffuse()?,
        [(_, b)] => mats.get(doc, *b, notes, tables)?,
        [_, (p, _), ..] => return Err(p.loc.err(format!("{}: more than one BSDF", o.what()))),
    };
    o.finish()?;
    Ok(ShapeOut::Object(Object {
        shape,
        transform: to_world,
        material,
        shading: None,
        segments: None,
        flip_normals,
        uv_transform: Default::default(),
    }))
}

/// `sphere`: `center` (default the origin), `radius` (default 1) under a uniform `to_world`.
fn sphere(o: &mut Obj, to_world: DMat4) -> Result<ShapeDesc, InputError> {
    let center = o.vec3_opt("center")?.unwrap_or(DVec3::ZERO);
    let radius = o.float("radius", 1.0)?;
    if !(radius > 0.0) {
        return Err(o.err(format!("radius = {radius} must be positive")));
    }
    let (sx, sy, sz) = (
        to_world.transform_vector3(DVec3::X).length(),
        to_world.transform_vector3(DVec3::Y).length(),
        to_world.transform_vector3(DVec3::Z).length(),
    );
    if (sx - sy).abs() > 1e-6 * sx || (sx - sz).abs() > 1e-6 * sx {
        return Err(o.err("a sphere's to_world must scale uniformly (Mitsuba ignores non-uniform scale with a warning; prism refuses it)"));
    }
    Ok(ShapeDesc::Sphere { center, radius })
}

/// `obj` / `ply`: the mesh file and how its normals are made (Mitsuba: face normals on request,
/// else the file's, else angle-weighted smooth ones).
fn mesh_file(o: &mut Obj, notes: &mut Notes) -> Result<ShapeDesc, InputError> {
    let Some((file, loc)) = o.string_opt("filename")? else {
        return Err(o.err("needs a <string name=\"filename\">"));
    };
    let path = o.doc.resolve(&o.node.dir, file);
    if !path.is_file() {
        return Err(loc.err(format!("{}: mesh file `{}` not found", o.what(), path.display())));
    }
    let normals = if o.bool("face_normals", false)? { MeshNormals::Face } else { MeshNormals::Smooth };
    if normals == MeshNormals::Smooth && !has_vertex_normals(&path) {
        notes.push(format!(
            "{}: `{}` has no vertex normals; smooth angle-weighted normals are computed as Mitsuba does \
             (Thürmer & Wüthrich 1998)",
            o.what(),
            path.display()
        ));
    }
    Ok(ShapeDesc::MeshFile { path, normals })
}

/// Whether a mesh file stores per-vertex normals: an OBJ with `vn` lines, a PLY whose vertex
/// element has `nx`. (Unreadable files are left to the mesh loader to report.)
fn has_vertex_normals(path: &std::path::Path) -> bool {
    let Ok(bytes) = crate::limits::read_bytes(path) else { return true };
    let is_ply = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ply"));
    if is_ply {
        let end = bytes.windows(10).position(|w| w == b"end_header").unwrap_or(bytes.len());
        let header = String::from_utf8_lossy(&bytes[..end]);
        return header.lines().any(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            t.first() == Some(&"property") && t.last() == Some(&"nx")
        });
    }
    bytes.split(|&b| b == b'\n').any(|l| l.trim_ascii_start().starts_with(b"vn "))
}
