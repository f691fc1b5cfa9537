//! The parsed Mitsuba 3 XML document: a tree of objects (`Node`) whose properties (`Prop`) carry
//! typed values (`Value`) and the place in the input they came from (`Loc`). The reader
//! (`super::xml`) builds it; `super::build` and the plugin readers read it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{DMat4, DVec3};

use crate::error::{InputError, Location};

/// Where something is in the input.
#[derive(Clone, Debug, PartialEq)]
pub struct Loc {
    /// The file (as named by the user or the `<include>`).
    pub file: Arc<str>,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
}

impl Loc {
    /// As an error [`Location`].
    pub fn location(&self) -> Location {
        Location::at(self.file.to_string(), self.line, self.col)
    }

    /// An input error here.
    pub fn err(&self, msg: impl Into<String>) -> InputError {
        InputError::new(self.location(), msg)
    }
}

/// A `<spectrum>` property as written.
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumText {
    /// `value="c"`: the same value at every wavelength.
    Uniform(f64),
    /// `value="λ:v, …"` or the pairs of a `filename=` file (zero outside their range).
    Pairs {
        /// (wavelength nm, value), ascending.
        pairs: Vec<(f64, f64)>,
        /// Where they came from (`value` or the file name), for messages.
        source: String,
    },
}

/// A property value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `<float>`.
    Float(f64),
    /// `<integer>`.
    Int(i64),
    /// `<boolean>`.
    Bool(bool),
    /// `<string>`.
    Str(String),
    /// `<point>`.
    Point(DVec3),
    /// `<vector>`.
    Vector(DVec3),
    /// `<rgb>`.
    Rgb(DVec3),
    /// `<spectrum>` as written.
    Spectrum(SpectrumText),
    /// `<transform>`, composed.
    Transform(DMat4),
    /// A nested object (index into [`Doc::nodes`]).
    Object(usize),
    /// `<ref id>` before resolution.
    Ref(String),
}

impl Value {
    /// The tag that writes this kind of value (for messages).
    pub fn tag(&self) -> &'static str {
        match self {
            Value::Float(_) => "float",
            Value::Int(_) => "integer",
            Value::Bool(_) => "boolean",
            Value::Str(_) => "string",
            Value::Point(_) => "point",
            Value::Vector(_) => "vector",
            Value::Rgb(_) => "rgb",
            Value::Spectrum(_) => "spectrum",
            Value::Transform(_) => "transform",
            Value::Object(_) | Value::Ref(_) => "object",
        }
    }
}

/// A named property of an object.
#[derive(Clone, Debug)]
pub struct Prop {
    /// The `name` attribute.
    pub name: String,
    /// The value.
    pub value: Value,
    /// Where it is.
    pub loc: Loc,
}

/// An object element (`<scene>`, `<bsdf>`, `<shape>`, `<spectrum type=…>`, …).
#[derive(Clone, Debug)]
pub struct Node {
    /// The element's tag; a `<spectrum type=…>` plugin is `spectrum`.
    pub class: String,
    /// The `type` attribute (`scene` for the root).
    pub plugin: String,
    /// The `id` attribute, if any.
    pub id: Option<String>,
    /// The element's properties, in file order.
    pub props: Vec<Prop>,
    /// Where the element is.
    pub loc: Loc,
    /// Directory of the file the element came from (relative file names start there).
    pub dir: PathBuf,
    /// From a version-1 file (Mitsuba 0.6): `diffuse_reflectance` of `diffuse` is `reflectance`.
    pub v1: bool,
}

/// A parsed scene file: node 0 is the root `<scene>`.
#[derive(Debug)]
pub struct Doc {
    /// All elements; node 0 is the root `<scene>`.
    pub nodes: Vec<Node>,
    /// `id` attribute → node index.
    pub ids: HashMap<String, usize>,
    /// Extra search directories from `<path value>` elements, in order.
    pub search: Vec<PathBuf>,
    /// The main scene file's directory.
    pub base: PathBuf,
}

impl Doc {
    /// Resolve a file name the way Mitsuba's file resolver does: absolute paths stay; otherwise
    /// the element's own directory, then `<path>` directories (latest first), then the scene's.
    pub fn resolve(&self, dir: &Path, file: &str) -> PathBuf {
        let p = Path::new(file);
        if p.is_absolute() {
            return p.to_path_buf();
        }
        let mut dirs = vec![dir.to_path_buf()];
        dirs.extend(self.search.iter().rev().cloned());
        dirs.push(self.base.clone());
        dirs.iter().map(|d| d.join(p)).find(|c| c.exists()).unwrap_or_else(|| dir.join(p))
    }
}

/// Replace every `Value::Ref` by the object it names.
pub(super) fn resolve_refs(doc: &mut Doc) -> Result<(), InputError> {
    for n in 0..doc.nodes.len() {
        for p in 0..doc.nodes[n].props.len() {
            if let Value::Ref(id) = &doc.nodes[n].props[p].value {
                let Some(&idx) = doc.ids.get(id) else {
                    let ids: Vec<&str> = doc.ids.keys().map(String::as_str).collect();
                    return Err(doc.nodes[n].props[p]
                        .loc
                        .err(format!("<ref id=\"{id}\">: no object has this id"))
                        .with_hint(crate::error::did_you_mean(id, &ids)));
                };
                doc.nodes[n].props[p].value = Value::Object(idx);
            }
        }
    }
    // a reference cycle (an object containing itself) cannot be built
    fn visit(doc: &Doc, n: usize, path: &mut Vec<usize>) -> Result<(), InputError> {
        if path.contains(&n) {
            return Err(doc.nodes[n].loc.err("circular reference: an object refers to itself"));
        }
        path.push(n);
        for p in &doc.nodes[n].props {
            if let Value::Object(c) = p.value {
                visit(doc, c, path)?;
            }
        }
        path.pop();
        Ok(())
    }
    visit(doc, 0, &mut Vec::new())
}
