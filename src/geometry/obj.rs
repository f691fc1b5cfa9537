//! Wavefront OBJ meshes through `tobj` (triangulated, one index per vertex). All objects and
//! groups of the file become one mesh (as in Mitsuba); materials (`mtllib`, `usemtl`) are
//! ignored, since the scene assigns materials. Vertex normals and uvs are kept when every
//! vertex has them. Texture `v` is flipped (`v → 1 − v`) as Mitsuba 3's OBJ reader does, so a
//! hit's uv is the same as in Mitsuba (OBJ's v points up, image rows down).
//!
//! `tobj` reports what went wrong but not where; on an error the file is scanned again to name
//! the offending line (and, for an index out of range, the face).

use glam::{Vec2, Vec3};

use super::mesh::TriangleMesh;
use crate::error::{InputError, Location};

/// Parse OBJ text; `file` names it in messages.
pub fn parse_obj(file: &str, text: &str) -> Result<TriangleMesh, InputError> {
    check_references(file, text)?;
    let opts = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let mut reader = std::io::BufReader::new(text.as_bytes());
    let (models, _materials) =
        tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| locate(file, text, e))?;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    let (mut all_normals, mut all_uvs) = (true, true);
    let mut tris = Vec::new();
    for m in &models {
        let m = &m.mesh;
        let base = (positions.len()) as u32;
        let n = m.positions.len() / 3;
        positions.extend(m.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        all_normals &= m.normals.len() == 3 * n;
        all_uvs &= m.texcoords.len() == 2 * n;
        if all_normals {
            normals.extend(m.normals.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        }
        if all_uvs {
            uvs.extend(m.texcoords.chunks_exact(2).map(|p| Vec2::new(p[0], 1.0 - p[1])));
        }
        tris.extend(m.indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
    }
    let has = !positions.is_empty();
    TriangleMesh::new(
        file,
        positions,
        (all_normals && has).then_some(normals),
        (all_uvs && has).then_some(uvs),
        tris,
    )
}

/// Read and parse an OBJ file.
pub fn load_obj(path: &std::path::Path) -> crate::Result<TriangleMesh> {
    let bytes = crate::limits::read_bytes(path).map_err(|e| e.into_error(path))?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| {
        InputError::new(
            Location::file(&name),
            format!("OBJ file is not UTF-8 text (byte offset {})", e.utf8_error().valid_up_to()),
        )
    })?;
    Ok(parse_obj(&name, &text)?)
}

/// Counts of `v`, `vt`, `vn` lines in the whole file.
fn totals(text: &str) -> [usize; 3] {
    let total = |key: &str| text.lines().filter(|l| l.split_ascii_whitespace().next() == Some(key)).count();
    [total("v"), total("vt"), total("vn")]
}

/// The first reference of face `face` (its tokens `toks`) outside the file's `v`/`vt`/`vn`
/// lists: 1-based up to the list's length, or negative relative to the entries read so far.
/// Index 0 is never valid in OBJ.
fn bad_reference(
    at: &Location,
    face: usize,
    toks: &[&str],
    totals: [usize; 3],
    so_far: [usize; 3],
) -> Option<InputError> {
    for tok in toks {
        for (k, part) in tok.split('/').enumerate() {
            if part.is_empty() && k > 0 {
                continue;
            }
            let (count, kind) =
                [(totals[0], "vertex"), (totals[1], "texture coordinate"), (totals[2], "normal")][k.min(2)];
            let Ok(idx) = part.parse::<i64>() else {
                return Some(InputError::new(
                    at.clone(),
                    format!("face {face}: `{tok}` is not a vertex reference"),
                ));
            };
            let ok =
                if idx > 0 { idx as usize <= count } else { idx < 0 && so_far[k.min(2)] as i64 + idx >= 0 };
            if !ok {
                return Some(InputError::new(
                    at.clone(),
                    format!("face {face} refers to {kind} {idx}, out of range (the file has {count})"),
                ));
            }
        }
    }
    None
}

/// Check every face's `v/vt/vn` references before `tobj` reads the file (it accepts a `vn`
/// or `vt` index of 0, or one into an empty list, and drops the attribute silently).
fn check_references(file: &str, text: &str) -> Result<(), InputError> {
    let totals = totals(text);
    let (mut face, mut so_far) = (0, [0usize; 3]);
    for (i, line) in text.lines().enumerate() {
        let mut w = line.split_ascii_whitespace();
        match w.next() {
            Some("v") => so_far[0] += 1,
            Some("vt") => so_far[1] += 1,
            Some("vn") => so_far[2] += 1,
            Some("f") => {
                let toks: Vec<&str> = w.collect();
                let at = Location::line(file, i + 1);
                if toks.len() < 3 {
                    return Err(InputError::new(at, format!("face {face} has fewer than 3 vertices")));
                }
                if let Some(e) = bad_reference(&at, face, &toks, totals, so_far) {
                    return Err(e);
                }
                face += 1;
            }
            _ => {}
        }
    }
    Ok(())
}

/// Turn a `tobj` error into one that names the line.
fn locate(file: &str, text: &str, e: tobj::LoadError) -> InputError {
    use tobj::LoadError as E;
    let what = e.to_string();
    let totals = totals(text);
    let mut face = 0;
    let mut so_far = [0usize; 3]; // v, vt, vn seen before this line (for relative indices)
    for (i, line) in text.lines().enumerate() {
        let at = Location::line(file, i + 1);
        let mut w = line.split_ascii_whitespace();
        let key = w.next();
        let floats = |w: std::str::SplitAsciiWhitespace, min: usize| {
            let v: Vec<_> = w.map(str::parse::<f32>).collect();
            v.len() >= min && v.iter().all(Result::is_ok)
        };
        match key {
            Some("v") => so_far[0] += 1,
            Some("vt") => so_far[1] += 1,
            Some("vn") => so_far[2] += 1,
            _ => {}
        }
        match (key, &e) {
            (Some("v"), E::PositionParseError) if !floats(w.clone(), 3) => {
                return InputError::new(at, format!("bad vertex position `{}`", line.trim()));
            }
            (Some("vn"), E::NormalParseError) if !floats(w.clone(), 3) => {
                return InputError::new(at, format!("bad vertex normal `{}`", line.trim()));
            }
            (Some("vt"), E::TexcoordParseError) if !floats(w.clone(), 1) => {
                return InputError::new(at, format!("bad texture coordinate `{}`", line.trim()));
            }
            (Some("f"), _) => {
                let toks: Vec<&str> = w.collect();
                if toks.len() < 3 && matches!(e, E::FaceParseError | E::InvalidPolygon) {
                    return InputError::new(at, format!("face {face} has fewer than 3 vertices"));
                }
                if let Some(err) = bad_reference(&at, face, &toks, totals, so_far) {
                    return err;
                }
                face += 1;
            }
            _ => {}
        }
    }
    InputError::new(Location::file(file), format!("OBJ: {what}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUAD: &str = "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
                        f 1/1/1 2/2/1 3/3/1 4/4/1\n";

    #[test]
    fn quad_is_two_triangles_with_normals_and_uvs() {
        let m = parse_obj("q.obj", QUAD).unwrap();
        assert_eq!(m.triangle_count(), 2);
        assert_eq!(m.normals.as_ref().unwrap().len(), m.positions.len());
        assert_eq!(m.uvs.as_ref().unwrap().len(), m.positions.len());
        for i in 0..2 {
            assert_eq!(m.face_normal(i), Vec3::Z);
        }
    }

    #[test]
    fn errors_name_the_line_and_face() {
        let e = parse_obj("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n").unwrap_err();
        assert_eq!(e.location, Location::line("a.obj", 5));
        assert!(e.message.contains("face 1 refers to vertex 7"), "{e}");
        let e = parse_obj("b.obj", "v 0 0 0\nv 1 zero 0\n").unwrap_err();
        assert_eq!(e.location, Location::line("b.obj", 2), "{e}");
    }

    #[test]
    fn normal_and_uv_references_out_of_range_are_errors() {
        let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";
        for (face, what) in [
            ("f 1//1 2//1 3//1", "refers to normal 1, out of range (the file has 0)"),
            ("f 1//0 2//0 3//0", "refers to normal 0"),
            ("f 1/0 2/1 3/1", "refers to texture coordinate 0"),
        ] {
            let e = parse_obj("c.obj", &format!("{tri}{face}\n")).unwrap_err();
            assert_eq!(e.location, Location::line("c.obj", 5), "{e}");
            assert!(e.message.contains(what), "{face}: {e}");
        }
    }
}
