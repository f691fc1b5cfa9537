//! Mitsuba 3 XML → a tree of objects with typed, located properties.
//!
//! This is the scene-independent half of the reader: it knows the file format (tags, attributes,
//! `<default>` / `$name` substitution, `<include>`, `<path>`, transforms, references) but not
//! what any plugin means. It follows Mitsuba 3.9's parser (`src/core/parser.cpp`):
//!
//! * every attribute value of every element is substituted before it is read: each `$key`
//!   (longest keys first, `\$` escapes) is replaced by its value; a `$name` left over is an
//!   error. Values come from `-D name=value` first, then from `<default name value>` elements in
//!   document order (a default never overrides an earlier value);
//! * `<float>`, `<integer>`, `<boolean>` (`true`/`false`, any case), `<string>` need `name` and
//!   `value`; `<point>`/`<vector>` take `value="x, y, z"` (or one value for all three) or all of
//!   `x`, `y`, `z`; `<rgb>` takes one or three values; `<spectrum>` takes `value` (one number, or
//!   `λ:v` pairs separated by commas or spaces, increasing, at least two) or `filename` (`.spd`),
//!   and with a `type` attribute it is a spectrum plugin (an object);
//! * `<transform>` composes its children in order, each left-multiplying the matrix so far
//!   (`translate`, `rotate` (axis x/y/z or value, `angle` in degrees), `scale`, `matrix` (9 or 16
//!   row-major values), `lookat` (`origin`, `target`, optional `up`));
//! * an object without `name` is an unnamed argument (`_arg_N`); `<ref id>` names an object
//!   declared anywhere before the end of the file; ids are unique; a property given twice is
//!   an error; unknown tags and attributes are errors naming the tag and line:column.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::path::Path;
use std::sync::Arc;

use glam::{DMat4, DVec3};

use super::doc::resolve_refs;
pub use super::doc::{Doc, Loc, Node, Prop, SpectrumText, Value};
use super::text::{
    Attrs, Params, camel_to_underscore, numbers, parse_f64, parse_version, spd_file, spectrum_text,
    transform_step, xyz,
};
use super::text_pos::TextIndex;
use crate::error::{Error, InputError, Location};

/// Maximum element nesting (a real scene nests about six deep: scene, shape, bsdf, nested bsdf,
/// texture, property).
const MAX_NESTING: usize = 100;

/// Maximum `<include>` depth (Mitsuba's default).
const MAX_INCLUDE_DEPTH: usize = 15;

/// Parse the scene file `path` with the `-D` parameters `defines`.
pub fn parse_file(path: &Path, defines: &[(String, String)]) -> Result<Doc, Error> {
    let text = crate::limits::read_input(path)?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse(&path.display().to_string(), &text, &base, defines).map_err(Error::Input)
}

/// Parse scene text (`file` names it in messages; `base` is its directory).
pub fn parse(file: &str, text: &str, base: &Path, defines: &[(String, String)]) -> Result<Doc, InputError> {
    let mut params = Params { list: Vec::new() };
    for (k, v) in defines {
        if k.is_empty() || !k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(
                InputError::msg("a parameter name is letters, digits and `_`").in_file(format!("-D {k}={v}"))
            );
        }
        params.insert(k, v, true);
    }
    let mut budget = crate::limits::IncludeBudget::new()?;
    budget.take(text.len()).map_err(|m| InputError::msg(m).in_file(file))?;
    let mut p = Parser {
        budget,
        params,
        doc: Doc { nodes: Vec::new(), ids: HashMap::new(), search: Vec::new(), base: base.into() },
        prop_index: HashMap::new(),
        nesting: 0,
    };
    p.file(file, text, base, None, 0)?;
    resolve_refs(&mut p.doc)?;
    if let Some(unused) = p.params.list.iter().find(|q| q.from_cli && !q.used) {
        let name = &unused.key[1..];
        return Err(InputError::msg(format!("the scene never uses `${name}`"))
            .in_file(format!("-D {name}={}", unused.value))
            .with_hint("check the spelling against the scene's <default> names"));
    }
    Ok(p.doc)
}

struct Parser {
    /// Files and bytes the include graph has read (`docs/limits.md`).
    budget: crate::limits::IncludeBudget,
    params: Params,
    doc: Doc,
    /// `(node, property name)` → index in the node's `props`: the "given twice" check in O(1),
    /// not a scan of the node's properties (which made n unnamed objects O(n²)).
    prop_index: HashMap<(usize, String), usize>,
    /// Elements open around the one being read.
    nesting: usize,
}

const OBJECT_TAGS: &[&str] = &[
    "scene",
    "bsdf",
    "emitter",
    "film",
    "integrator",
    "sensor",
    "sampler",
    "shape",
    "texture",
    "rfilter",
    "medium",
    "phase",
    "volume",
];

const PROPERTY_TAGS: &[&str] = &[
    "float",
    "integer",
    "boolean",
    "string",
    "point",
    "vector",
    "rgb",
    "spectrum",
    "transform",
    "ref",
    "include",
    "default",
    "path",
    "alias",
];

impl Parser {
    fn file(
        &mut self,
        name: &str,
        text: &str,
        dir: &Path,
        parent: Option<(usize, &mut usize)>,
        depth: usize,
    ) -> Result<(), InputError> {
        if depth > MAX_INCLUDE_DEPTH {
            return Err(InputError::msg(format!("<include> nested deeper than {MAX_INCLUDE_DEPTH} levels"))
                .in_file(name));
        }
        let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
        let xml = roxmltree::Document::parse_with_options(text, opts).map_err(|e| {
            let p = e.pos();
            InputError::new(
                Location::at(name, p.row as usize, p.col as usize),
                format!("not well-formed XML: {e}"),
            )
        })?;
        let file: Arc<str> = name.into();
        let root = xml.root_element();
        let index = TextIndex::new(text);
        let loc_of = |pos: usize| {
            let (line, col) = index.pos(pos);
            Loc { file: file.clone(), line, col }
        };
        let rloc = loc_of(root.range().start);
        let version = root.attribute("version").ok_or_else(|| {
            rloc.err(format!("the root element <{}> has no `version` attribute", root.tag_name().name()))
                .with_hint("Mitsuba 3 scenes start with <scene version=\"3.0.0\">")
        })?;
        let major =
            parse_version(version).ok_or_else(|| rloc.err(format!("invalid version number `{version}`")))?;
        let ctx = FileCtx { loc_of: &loc_of, dir, depth, upgrade: major < 2 };
        match parent {
            None => {
                if root.tag_name().name() != "scene" {
                    return Err(
                        rloc.err(format!("the root element is <{}>, not <scene>", root.tag_name().name()))
                    );
                }
                self.element(root, None, &mut 0, &ctx)
            }
            Some((pidx, counter)) => {
                if root.tag_name().name() == "scene" {
                    // an included scene's children join the including element
                    self.check_element_attrs(root, &ctx, true)?;
                    for child in root.children().filter(|c| c.is_element()) {
                        self.element(child, Some(pidx), counter, &ctx)?;
                    }
                    Ok(())
                } else {
                    self.element(root, Some(pidx), counter, &ctx)
                }
            }
        }
    }

    fn check_element_attrs(
        &mut self,
        el: roxmltree::Node,
        ctx: &FileCtx,
        root: bool,
    ) -> Result<Attrs, InputError> {
        let attrs = self.attrs(el, ctx)?;
        if root {
            attrs.only(&["version", "type", "id", "name"])?;
        }
        Ok(attrs)
    }

    fn attrs(&mut self, el: roxmltree::Node, ctx: &FileCtx) -> Result<Attrs, InputError> {
        let loc = (ctx.loc_of)(el.range().start);
        let mut list = Vec::new();
        for a in el.attributes() {
            let aloc = (ctx.loc_of)(a.range_value().start);
            let v = self.params.substitute(a.value(), &aloc)?;
            list.push((a.name().to_string(), v, aloc));
        }
        Ok(Attrs { list, loc, tag: el.tag_name().name().to_string() })
    }

    fn add_prop(&mut self, parent: usize, name: String, value: Value, loc: Loc) -> Result<(), InputError> {
        let props = &mut self.doc.nodes[parent].props;
        match self.prop_index.entry((parent, name)) {
            Entry::Occupied(e) => {
                let prev = &props[*e.get()];
                Err(loc
                    .err(format!("property `{}` is given twice", prev.name))
                    .with_hint(format!("the first is at line {}:{}", prev.loc.line, prev.loc.col)))
            }
            Entry::Vacant(e) => {
                let name = e.key().1.clone();
                e.insert(props.len());
                props.push(Prop { name, value, loc });
                Ok(())
            }
        }
    }

    /// One element and everything inside it, at most [`MAX_NESTING`] elements deep (counted
    /// across includes): the reader recurses per level, and a thread's stack is finite.
    fn element(
        &mut self,
        el: roxmltree::Node,
        parent: Option<usize>,
        counter: &mut usize,
        ctx: &FileCtx,
    ) -> Result<(), InputError> {
        if self.nesting >= MAX_NESTING {
            return Err((ctx.loc_of)(el.range().start)
                .err(format!("elements nested deeper than {MAX_NESTING} levels")));
        }
        self.nesting += 1;
        let r = self.element_at(el, parent, counter, ctx);
        self.nesting -= 1;
        r
    }

    fn element_at(
        &mut self,
        el: roxmltree::Node,
        parent: Option<usize>,
        counter: &mut usize,
        ctx: &FileCtx,
    ) -> Result<(), InputError> {
        let tag = el.tag_name().name();
        let a = self.attrs(el, ctx)?;
        let is_object = OBJECT_TAGS.contains(&tag) || (tag == "spectrum" && a.get("type").is_some());
        if !is_object && !PROPERTY_TAGS.contains(&tag) {
            let hint = match tag {
                "translate" | "rotate" | "scale" | "matrix" | "lookat" => {
                    "transform steps go inside <transform name=\"to_world\">".into()
                }
                _ => crate::error::did_you_mean(tag, &[OBJECT_TAGS, PROPERTY_TAGS].concat()),
            };
            return Err(a.loc.err(format!("unsupported XML element <{tag}>")).with_hint(hint));
        }
        let Some(pidx) = parent else {
            return self.object(el, a, None, counter, ctx);
        };
        if is_object {
            return self.object(el, a, Some(pidx), counter, ctx);
        }
        if tag != "transform"
            && let Some(c) = el.children().find(|c| c.is_element())
        {
            let l = (ctx.loc_of)(c.range().start);
            return Err(l.err(format!("<{}> cannot appear inside the property <{tag}>", c.tag_name().name())));
        }
        match tag {
            "ref" => {
                a.only(&["id", "name"])?;
                let id = a.req("id")?.to_string();
                let n = match a.get("name") {
                    Some(n) => n.to_string(),
                    None => next_arg(counter),
                };
                self.add_prop(pidx, n, Value::Ref(id), a.loc.clone())
            }
            "default" => self.default(&a),
            "path" => self.search_path(&a, pidx, ctx),
            "include" => self.include(&a, pidx, counter, ctx),
            "alias" => self.alias(&a),
            _ => {
                let value = self.property_value(el, tag, &a, ctx)?;
                let n = a.req("name")?;
                let n = if ctx.upgrade { camel_to_underscore(n) } else { n.to_string() };
                self.add_prop(pidx, n, value, a.loc.clone())
            }
        }
    }

    /// The value of a named property element (`<float>` … `<transform>`).
    fn property_value(
        &mut self,
        el: roxmltree::Node,
        tag: &str,
        a: &Attrs,
        ctx: &FileCtx,
    ) -> Result<Value, InputError> {
        Ok(match tag {
            "spectrum" => {
                a.only(&["name", "value", "filename"])?;
                match (a.get("value"), a.get("filename")) {
                    (Some(v), None) => Value::Spectrum(spectrum_text(v, a.at("value"))?),
                    (None, Some(f)) => {
                        let path = self.doc.resolve(ctx.dir, f);
                        Value::Spectrum(spd_file(&path, a.at("filename"))?)
                    }
                    _ => return Err(a.loc.err("<spectrum> takes either `value` or `filename` (not both)")),
                }
            }
            "transform" => {
                a.only(&["name"])?;
                let mut m = DMat4::IDENTITY;
                for step in el.children().filter(|c| c.is_element()) {
                    let sa = self.attrs(step, ctx)?;
                    m = transform_step(&sa)? * m;
                }
                Value::Transform(m)
            }
            _ => scalar_value(tag, a)?,
        })
    }

    /// `<default name value>`: a value for `$name` unless one is given already.
    fn default(&mut self, a: &Attrs) -> Result<(), InputError> {
        a.only(&["name", "value"])?;
        let (n, v) = (a.req("name")?, a.req("value")?);
        if n.is_empty() {
            return Err(a.at("name").err("<default> needs a non-empty `name`"));
        }
        self.params.insert(n, v, false);
        Ok(())
    }

    /// `<path value>`: a folder to search for files (relative to the file, then the scene's).
    fn search_path(&mut self, a: &Attrs, pidx: usize, ctx: &FileCtx) -> Result<(), InputError> {
        a.only(&["value"])?;
        if pidx != 0 {
            return Err(a.loc.err("<path> can only appear directly inside <scene>"));
        }
        let v = a.req("value")?;
        let mut p = ctx.dir.join(v);
        if !p.exists() {
            p = self.doc.base.join(v);
        }
        if !p.is_dir() {
            return Err(a.at("value").err(format!("<path>: folder `{v}` not found")));
        }
        self.doc.search.push(p);
        Ok(())
    }

    /// `<include filename>`: the file's elements join element `pidx`.
    fn include(
        &mut self,
        a: &Attrs,
        pidx: usize,
        counter: &mut usize,
        ctx: &FileCtx,
    ) -> Result<(), InputError> {
        a.only(&["filename", "name"])?;
        let f = a.req("filename")?;
        let p = self.doc.resolve(ctx.dir, f);
        let text = crate::limits::read_text(&p)
            .map_err(|e| a.at("filename").err(format!("cannot read included file `{}`: {e}", p.display())))?;
        self.budget.take(text.len()).map_err(|m| a.at("filename").err(m))?;
        let dir = p.parent().map(Path::to_path_buf).unwrap_or_default();
        self.file(&p.display().to_string(), &text, &dir, Some((pidx, counter)), ctx.depth + 1)
    }

    /// `<alias id as>`: a second id for an object declared before.
    fn alias(&mut self, a: &Attrs) -> Result<(), InputError> {
        a.only(&["id", "as"])?;
        let (src, dst) = (a.req("id")?, a.req("as")?);
        let Some(&idx) = self.doc.ids.get(src) else {
            return Err(a.at("id").err(format!("<alias>: no object with id `{src}` before this point")));
        };
        if self.doc.ids.contains_key(dst) {
            return Err(a.at("as").err(format!("<alias>: id `{dst}` already exists")));
        }
        self.doc.ids.insert(dst.to_string(), idx);
        Ok(())
    }

    fn object(
        &mut self,
        el: roxmltree::Node,
        a: Attrs,
        parent: Option<usize>,
        counter: &mut usize,
        ctx: &FileCtx,
    ) -> Result<(), InputError> {
        let tag = el.tag_name().name();
        if parent.is_none() {
            a.only(&["version", "type", "id", "name"])?;
        } else {
            a.only(&["type", "id", "name"])?;
            a.req("type")?;
            if tag == "scene" {
                return Err(a.loc.err("<scene> can only be the root element"));
            }
        }
        let idx = self.doc.nodes.len();
        let id = a.get("id").map(str::to_string);
        if let Some(id) = &id {
            if let Some(&prev) = self.doc.ids.get(id) {
                let p = &self.doc.nodes[prev].loc;
                return Err(a
                    .at("id")
                    .err(format!("duplicate id `{id}`"))
                    .with_hint(format!("the first is at {}:{}:{}", p.file, p.line, p.col)));
            }
            self.doc.ids.insert(id.clone(), idx);
        }
        self.doc.nodes.push(Node {
            class: tag.to_string(),
            plugin: a.get("type").unwrap_or("scene").to_string(),
            id,
            props: Vec::new(),
            loc: a.loc.clone(),
            dir: ctx.dir.to_path_buf(),
            v1: ctx.upgrade,
        });
        if let Some(p) = parent {
            let n = match a.get("name") {
                Some(n) => n.to_string(),
                None => next_arg(counter),
            };
            self.add_prop(p, n, Value::Object(idx), a.loc.clone())?;
        }
        let mut child_counter = 0;
        for child in el.children().filter(|c| c.is_element()) {
            self.element(child, Some(idx), &mut child_counter, ctx)?;
        }
        Ok(())
    }
}

struct FileCtx<'a> {
    loc_of: &'a dyn Fn(usize) -> Loc,
    dir: &'a Path,
    depth: usize,
    /// Version < 2 file: property names are upgraded from camelCase.
    upgrade: bool,
}

fn next_arg(counter: &mut usize) -> String {
    let n = format!("_arg_{counter}");
    *counter += 1;
    n
}

/// The value of `<float>`, `<integer>`, `<boolean>`, `<string>`, `<point>`, `<vector>` or
/// `<rgb>` (the property tags read from attributes alone).
fn scalar_value(tag: &str, a: &Attrs) -> Result<Value, InputError> {
    Ok(match tag {
        "float" => {
            a.only(&["name", "value"])?;
            Value::Float(parse_f64(a.req("value")?, a.at("value"))?)
        }
        "integer" => {
            a.only(&["name", "value"])?;
            let s = a.req("value")?;
            Value::Int(
                s.trim().parse::<i64>().map_err(|_| a.at("value").err(format!("`{s}` is not an integer")))?,
            )
        }
        "boolean" => {
            a.only(&["name", "value"])?;
            let s = a.req("value")?;
            match s.to_ascii_lowercase().as_str() {
                "true" => Value::Bool(true),
                "false" => Value::Bool(false),
                _ => return Err(a.at("value").err(format!("`{s}` is not a boolean (use true or false)"))),
            }
        }
        "string" => {
            a.only(&["name", "value"])?;
            Value::Str(a.req("value")?.to_string())
        }
        "point" | "vector" => {
            a.only(&["name", "value", "x", "y", "z"])?;
            let v = xyz(a, None)?;
            if tag == "point" { Value::Point(v) } else { Value::Vector(v) }
        }
        _ => {
            // "rgb"
            a.only(&["name", "value"])?;
            let s = a.req("value")?;
            let n = numbers(s, a.at("value"))?;
            match n.as_slice() {
                [v] => Value::Rgb(DVec3::splat(*v)),
                [r, g, b] => Value::Rgb(DVec3::new(*r, *g, *b)),
                _ => {
                    return Err(a
                        .at("value")
                        .err(format!("<rgb> takes one or three values, found {}", n.len())));
                }
            }
        }
    })
}
