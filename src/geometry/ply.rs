//! PLY meshes (Turk 1994): `ascii`, `binary_little_endian` and `binary_big_endian`.
//!
//! Reads the `vertex` element's `x y z`, optional `nx ny nz` and optional texture coordinates
//! (`u v`, `s t`, `texture_u texture_v` or `texture_s texture_t`), and the `face` element's
//! `vertex_indices` (or `vertex_index`) list; polygons are fanned into triangles. Every other
//! element and property is parsed and skipped. Errors name the file and the header or body line
//! (ASCII) or the byte offset (binary); a face index out of range names the face.

use glam::{Vec2, Vec3};

use super::mesh::TriangleMesh;
use crate::error::{InputError, Location};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
struct Property {
    name: String,
    /// `Some(count type)` for a list property.
    list: Option<Scalar>,
    ty: Scalar,
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Property>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Ascii,
    Binary { little: bool },
}

/// Reads values one after another from the body, with positions for messages.
trait Body {
    /// Called before each element instance.
    fn begin_instance(&mut self);
    fn scalar(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64, InputError>;
    /// Called after each element instance (ASCII: the line must be used up).
    fn end_instance(&mut self, what: &dyn Fn() -> String) -> Result<(), InputError>;
    /// Where the current instance is: `line N` or `byte offset N` (in the whole file).
    fn here(&self) -> String;
}

struct Binary<'a> {
    file: &'a str,
    /// the whole file: offsets in messages are file offsets
    data: &'a [u8],
    pos: usize,
    start: usize,
    little: bool,
}

impl Body for Binary<'_> {
    fn begin_instance(&mut self) {
        self.start = self.pos;
    }

    fn scalar(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64, InputError> {
        let n = ty.size();
        let Some(b) = self.data.get(self.pos..self.pos + n) else {
            return Err(InputError::new(
                Location::file(self.file),
                format!("unexpected end of data at byte offset {} while reading {}", self.pos, what()),
            )
            .with_hint("the file is truncated or the header's element counts are wrong"));
        };
        self.pos += n;
        let mut a = [0u8; 8];
        a[..n].copy_from_slice(b);
        if !self.little {
            a[..n].reverse();
        }
        Ok(match ty {
            Scalar::I8 => a[0] as i8 as f64,
            Scalar::U8 => a[0] as f64,
            Scalar::I16 => i16::from_le_bytes([a[0], a[1]]) as f64,
            Scalar::U16 => u16::from_le_bytes([a[0], a[1]]) as f64,
            Scalar::I32 => i32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
            Scalar::U32 => u32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
            Scalar::F32 => f32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
            Scalar::F64 => f64::from_le_bytes(a),
        })
    }

    fn end_instance(&mut self, _: &dyn Fn() -> String) -> Result<(), InputError> {
        Ok(())
    }

    fn here(&self) -> String {
        format!("byte offset {}", self.start)
    }
}

struct Ascii<'a> {
    file: &'a str,
    lines: std::str::Lines<'a>,
    /// file line number of the last line taken from `lines`
    line: usize,
    /// tokens left on the current instance's line (`None` between instances)
    toks: Option<std::str::SplitAsciiWhitespace<'a>>,
}

impl Body for Ascii<'_> {
    fn begin_instance(&mut self) {
        self.toks = None;
        for l in self.lines.by_ref() {
            self.line += 1;
            if !l.trim().is_empty() {
                self.toks = Some(l.split_ascii_whitespace());
                return;
            }
        }
    }

    fn scalar(&mut self, ty: Scalar, what: &dyn Fn() -> String) -> Result<f64, InputError> {
        let Some(tok) = self.toks.as_mut().and_then(|t| t.next()) else {
            return Err(InputError::new(
                Location::line(self.file, self.line.max(1)),
                format!("missing value for {}", what()),
            )
            .with_hint("each element is one line; the file is truncated or a line is short"));
        };
        let v = match ty {
            Scalar::F32 | Scalar::F64 => tok.parse::<f64>().ok(),
            _ => tok.parse::<i64>().ok().map(|i| i as f64),
        };
        v.ok_or_else(|| {
            InputError::new(
                Location::line(self.file, self.line),
                format!("`{tok}` is not a valid {ty:?} for {}", what()),
            )
        })
    }

    fn end_instance(&mut self, what: &dyn Fn() -> String) -> Result<(), InputError> {
        if let Some(t) = self.toks.as_mut().and_then(|t| t.next()) {
            return Err(InputError::new(
                Location::line(self.file, self.line),
                format!("unexpected `{t}` after {}", what()),
            ));
        }
        Ok(())
    }

    fn here(&self) -> String {
        format!("line {}", self.line)
    }
}

/// Parse a PLY file's bytes; `file` names it in messages.
pub fn parse_ply(file: &str, bytes: &[u8]) -> Result<TriangleMesh, InputError> {
    let at = |line: usize| Location::line(file, line);
    // the header is ASCII up to and including "end_header\n"
    let end = find_end_header(bytes).ok_or_else(|| {
        InputError::new(Location::file(file), "no `end_header` line: not a PLY file or a truncated header")
    })?;
    let header = std::str::from_utf8(&bytes[..end])
        .map_err(|_| InputError::new(Location::file(file), "PLY header is not ASCII text"))?;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut header_lines = 0;
    for (i, raw) in header.lines().enumerate() {
        let line = i + 1;
        header_lines = line;
        let mut w = raw.split_ascii_whitespace();
        let key = w.next();
        if line == 1 {
            if key != Some("ply") || w.next().is_some() {
                return Err(InputError::new(at(1), "not a PLY file (the first line must be `ply`)"));
            }
            continue;
        }
        match key {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => {
                format = Some(match (w.next(), w.next()) {
                    (Some("ascii"), Some("1.0")) => Format::Ascii,
                    (Some("binary_little_endian"), Some("1.0")) => Format::Binary { little: true },
                    (Some("binary_big_endian"), Some("1.0")) => Format::Binary { little: false },
                    _ => {
                        return Err(InputError::new(
                            at(line),
                            format!("unsupported PLY format `{}`", raw.trim()),
                        )
                        .with_hint("expected ascii, binary_little_endian or binary_big_endian 1.0"));
                    }
                })
            }
            Some("element") => {
                let (Some(name), Some(count), None) = (w.next(), w.next(), w.next()) else {
                    return Err(InputError::new(at(line), "expected `element NAME COUNT`"));
                };
                let count = count.parse().map_err(|_| {
                    InputError::new(at(line), format!("element count `{count}` is not a number"))
                })?;
                elements.push(Element { name: name.to_string(), count, props: Vec::new() });
            }
            Some("property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(InputError::new(at(line), "`property` before any `element`"));
                };
                let toks: Vec<&str> = w.collect();
                let bad_type = |t: &str| {
                    InputError::new(at(line), format!("unknown property type `{t}`"))
                        .with_hint("char uchar short ushort int uint float double (or int8 … float64)")
                };
                let prop = match toks.as_slice() {
                    ["list", ct, it, name] => Property {
                        name: name.to_string(),
                        list: Some(Scalar::parse(ct).ok_or_else(|| bad_type(ct))?),
                        ty: Scalar::parse(it).ok_or_else(|| bad_type(it))?,
                    },
                    [ty, name] => Property {
                        name: name.to_string(),
                        list: None,
                        ty: Scalar::parse(ty).ok_or_else(|| bad_type(ty))?,
                    },
                    _ => {
                        return Err(InputError::new(
                            at(line),
                            "expected `property TYPE NAME` or `property list CT T NAME`",
                        ));
                    }
                };
                el.props.push(prop);
            }
            Some("end_header") => {}
            Some(k) => return Err(InputError::new(at(line), format!("unknown PLY header keyword `{k}`"))),
        }
    }
    let format = format.ok_or_else(|| InputError::new(at(2), "PLY header has no `format` line"))?;
    match format {
        Format::Ascii => {
            let text = std::str::from_utf8(&bytes[end..])
                .map_err(|_| InputError::new(Location::file(file), "ASCII PLY body is not valid text"))?;
            read_body(
                file,
                &elements,
                &mut Ascii { file, lines: text.lines(), line: header_lines, toks: None },
            )
        }
        Format::Binary { little } => {
            read_body(file, &elements, &mut Binary { file, data: bytes, pos: end, start: end, little })
        }
    }
}

fn find_end_header(bytes: &[u8]) -> Option<usize> {
    let key = b"end_header";
    let mut i = 0;
    while i + key.len() <= bytes.len() {
        if &bytes[i..i + key.len()] == key && (i == 0 || bytes[i - 1] == b'\n') {
            let mut j = i + key.len();
            if bytes.get(j) == Some(&b'\r') {
                j += 1;
            }
            return (bytes.get(j) == Some(&b'\n')).then_some(j + 1).or((j == bytes.len()).then_some(j));
        }
        i += 1;
    }
    None
}

const UV_NAMES: [(&str, &str); 4] =
    [("u", "v"), ("s", "t"), ("texture_u", "texture_v"), ("texture_s", "texture_t")];

fn read_body(file: &str, elements: &[Element], src: &mut dyn Body) -> Result<TriangleMesh, InputError> {
    let mut positions: Vec<Vec3> = Vec::new();
    let mut normals: Option<Vec<Vec3>> = None;
    let mut uvs: Option<Vec<Vec2>> = None;
    let mut tris: Vec<[u32; 3]> = Vec::new();
    let mut short_faces = 0;
    let mut have_vertices = false;
    for el in elements {
        // allocation is bounded by what the file could hold, not by what the header claims
        let reserve = el.count.min(1 << 20);
        let find = |n: &str| el.props.iter().position(|p| p.name == n && p.list.is_none());
        let (is_vertex, is_face) = (el.name == "vertex", el.name == "face");
        let xyz = [find("x"), find("y"), find("z")];
        let nxyz = [find("nx"), find("ny"), find("nz")];
        let uv = UV_NAMES.iter().find_map(|(a, b)| Some([find(a)?, find(b)?]));
        let list = el
            .props
            .iter()
            .position(|p| p.list.is_some() && (p.name == "vertex_indices" || p.name == "vertex_index"));
        if is_vertex {
            if xyz.iter().any(Option::is_none) {
                return Err(InputError::new(
                    Location::file(file),
                    "the `vertex` element has no x, y and z properties",
                ));
            }
            have_vertices = true;
            positions.reserve(reserve);
            if nxyz.iter().all(Option::is_some) {
                normals = Some(Vec::with_capacity(reserve));
            }
            if uv.is_some() {
                uvs = Some(Vec::with_capacity(reserve));
            }
        }
        if is_face && list.is_none() {
            return Err(InputError::new(
                Location::file(file),
                "the `face` element has no `vertex_indices` list",
            ));
        }
        let mut vals = vec![0f64; el.props.len()];
        let mut poly: Vec<i64> = Vec::new();
        for k in 0..el.count {
            src.begin_instance();
            poly.clear();
            for (pi, p) in el.props.iter().enumerate() {
                let what = || format!("property `{}` of {} {k}", p.name, el.name);
                match p.list {
                    None => vals[pi] = src.scalar(p.ty, &what)?,
                    Some(ct) => {
                        let n = src.scalar(ct, &what)?;
                        if !(n >= 0.0) || n.fract() != 0.0 {
                            return Err(InputError::new(
                                Location::file(file),
                                format!("{} {k} at {}: bad list length {n}", el.name, src.here()),
                            ));
                        }
                        for _ in 0..n as usize {
                            let v = src.scalar(p.ty, &what)?;
                            if Some(pi) == list {
                                poly.push(v as i64);
                            }
                        }
                    }
                }
            }
            src.end_instance(&|| format!("{} {k}", el.name))?;
            if is_vertex {
                let g = |i: Option<usize>| vals[i.unwrap()] as f32;
                positions.push(Vec3::new(g(xyz[0]), g(xyz[1]), g(xyz[2])));
                if let Some(ns) = &mut normals {
                    ns.push(Vec3::new(g(nxyz[0]), g(nxyz[1]), g(nxyz[2])));
                }
                if let (Some(t), Some([a, b])) = (&mut uvs, uv) {
                    t.push(Vec2::new(vals[a] as f32, vals[b] as f32));
                }
            } else if is_face {
                let nv = positions.len();
                if let Some(&bad) = poly.iter().find(|&&i| i < 0 || i as usize >= nv) {
                    let hint = if have_vertices {
                        format!("the file has {nv} vertices")
                    } else {
                        "no vertex element precedes the faces".into()
                    };
                    return Err(InputError::new(
                        Location::file(file),
                        format!("face {k} (at {}) refers to vertex {bad}, out of range ({hint})", src.here()),
                    ));
                }
                if poly.len() < 3 {
                    short_faces += 1;
                }
                for j in 1..poly.len().saturating_sub(1) {
                    tris.push([poly[0] as u32, poly[j] as u32, poly[j + 1] as u32]);
                }
            }
        }
    }
    if !have_vertices {
        return Err(InputError::new(Location::file(file), "the PLY file has no `vertex` element"));
    }
    let mut mesh = TriangleMesh::new(file, positions, normals, uvs, tris).map_err(|e| e.in_file(file))?;
    mesh.degenerate_skipped += short_faces;
    Ok(mesh)
}

/// Read and parse a PLY file.
pub fn load_ply(path: &std::path::Path) -> crate::Result<TriangleMesh> {
    let bytes = crate::limits::read_bytes(path).map_err(|e| e.into_error(path))?;
    Ok(parse_ply(&path.display().to_string(), &bytes)?)
}
