//! Reading one object's properties the way a Mitsuba plugin does: typed getters with defaults,
//! every property either read or on the object's accept-and-ignore list, anything left over an
//! error naming the property, its object and its line:column (Mitsuba: "unreferenced property").

use glam::{DMat4, DVec3};

use super::xml::{Doc, Loc, Node, Prop, Value};
use crate::error::{InputError, did_you_mean};

/// One object being read.
pub struct Obj<'a> {
    /// The document.
    pub doc: &'a Doc,
    /// The object's element.
    pub node: &'a Node,
    /// Its index in [`Doc::nodes`].
    pub idx: usize,
    used: Vec<bool>,
    /// Names the plugin understands (for "did you mean").
    known: Vec<String>,
}

impl<'a> Obj<'a> {
    /// Start reading node `idx` of `doc` (no property used yet).
    pub fn new(doc: &'a Doc, idx: usize) -> Self {
        let node = &doc.nodes[idx];
        Obj { doc, node, idx, used: vec![false; node.props.len()], known: Vec::new() }
    }

    /// `<bsdf type="diffuse">` (with the id if any), for messages.
    pub fn what(&self) -> String {
        match &self.node.id {
            Some(id) => format!("<{} type=\"{}\" id=\"{id}\">", self.node.class, self.node.plugin),
            None => format!("<{} type=\"{}\">", self.node.class, self.node.plugin),
        }
    }

    /// The element's `type` attribute.
    pub fn plugin(&self) -> &'a str {
        &self.node.plugin
    }

    /// Where the element is.
    pub fn loc(&self) -> &'a Loc {
        &self.node.loc
    }

    /// An error at the object's element.
    pub fn err(&self, msg: impl Into<String>) -> InputError {
        self.node.loc.err(format!("{}: {}", self.what(), msg.into()))
    }

    /// An error at a property's element.
    pub fn err_at(&self, p: &Prop, msg: impl Into<String>) -> InputError {
        p.loc.err(format!("{}: {}", self.what(), msg.into()))
    }

    /// The property `name`, marking it read.
    pub fn prop(&mut self, name: &str) -> Option<&'a Prop> {
        if !self.known.iter().any(|k| k == name) {
            self.known.push(name.to_string());
        }
        let i = self.node.props.iter().position(|p| p.name == name)?;
        self.used[i] = true;
        Some(&self.node.props[i])
    }

    /// Is there a property `name`? (Does not mark it used.)
    pub fn has(&self, name: &str) -> bool {
        self.node.props.iter().any(|p| p.name == name)
    }

    fn wrong(&self, p: &Prop, want: &str) -> InputError {
        self.err_at(p, format!("`{}` must be {want}, not a <{}>", p.name, p.value.tag()))
    }

    /// The number `name` (float or integer), if given; marks it used.
    pub fn float_opt(&mut self, name: &str) -> Result<Option<f64>, InputError> {
        let Some(p) = self.prop(name) else { return Ok(None) };
        match p.value {
            Value::Float(v) => Ok(Some(v)),
            Value::Int(i) => Ok(Some(i as f64)),
            _ => Err(self.wrong(p, "a <float>")),
        }
    }

    /// The number `name`, or `default`.
    pub fn float(&mut self, name: &str, default: f64) -> Result<f64, InputError> {
        Ok(self.float_opt(name)?.unwrap_or(default))
    }

    /// The integer `name`, if given; marks it used.
    pub fn int_opt(&mut self, name: &str) -> Result<Option<i64>, InputError> {
        let Some(p) = self.prop(name) else { return Ok(None) };
        match p.value {
            Value::Int(i) => Ok(Some(i)),
            _ => Err(self.wrong(p, "an <integer>")),
        }
    }

    /// The integer `name`, or `default`.
    pub fn int(&mut self, name: &str, default: i64) -> Result<i64, InputError> {
        Ok(self.int_opt(name)?.unwrap_or(default))
    }

    /// The boolean `name`, or `default`.
    pub fn bool(&mut self, name: &str, default: bool) -> Result<bool, InputError> {
        let Some(p) = self.prop(name) else { return Ok(default) };
        match p.value {
            Value::Bool(b) => Ok(b),
            _ => Err(self.wrong(p, "a <boolean>")),
        }
    }

    /// The string `name` and where it is, if given; marks it used.
    pub fn string_opt(&mut self, name: &str) -> Result<Option<(&'a str, &'a Loc)>, InputError> {
        let Some(p) = self.prop(name) else { return Ok(None) };
        match &p.value {
            Value::Str(s) => Ok(Some((s.as_str(), &p.loc))),
            _ => Err(self.wrong(p, "a <string>")),
        }
    }

    /// A string that must be one of `choices` (compared without case, as Mitsuba does).
    pub fn choice(
        &mut self,
        name: &str,
        choices: &[&'static str],
        default: &'static str,
    ) -> Result<&'static str, InputError> {
        let Some((s, loc)) = self.string_opt(name)? else { return Ok(default) };
        choices.iter().find(|c| c.eq_ignore_ascii_case(s)).copied().ok_or_else(|| {
            loc.err(format!("{}: `{name}` = `{s}` is not supported", self.what()))
                .with_hint(did_you_mean(s, choices))
        })
    }

    /// The point or vector `name`, if given; marks it used.
    pub fn vec3_opt(&mut self, name: &str) -> Result<Option<DVec3>, InputError> {
        let Some(p) = self.prop(name) else { return Ok(None) };
        match p.value {
            Value::Point(v) | Value::Vector(v) => Ok(Some(v)),
            _ => Err(self.wrong(p, "a <point> or <vector>")),
        }
    }

    /// The transform `name` as a matrix, if given; marks it used.
    pub fn transform_opt(&mut self, name: &str) -> Result<Option<DMat4>, InputError> {
        let Some(p) = self.prop(name) else { return Ok(None) };
        match p.value {
            Value::Transform(m) => Ok(Some(m)),
            _ => Err(self.wrong(p, "a <transform>")),
        }
    }

    /// Every nested object (named or not) of the given class, marking them read.
    pub fn children(&mut self, class: &str) -> Vec<(&'a Prop, usize)> {
        let mut out = Vec::new();
        for (i, p) in self.node.props.iter().enumerate() {
            if let Value::Object(c) = p.value
                && self.doc.nodes[c].class == class
            {
                self.used[i] = true;
                out.push((p, c));
            }
        }
        out
    }

    /// Accept and ignore these properties: they do not change a direct-lighting image.
    pub fn ignore(&mut self, names: &[&str]) {
        for n in names {
            let _ = self.prop(n);
        }
    }

    /// Error on the first property nobody read (Mitsuba's "unreferenced property").
    pub fn finish(self) -> Result<(), InputError> {
        let Some(i) = self.used.iter().position(|u| !u) else { return Ok(()) };
        let p = &self.node.props[i];
        let known: Vec<&str> = self.known.iter().map(String::as_str).collect();
        let what = match p.value {
            Value::Object(c) => {
                let n = &self.doc.nodes[c];
                format!("a nested <{} type=\"{}\"> is not supported here", n.class, n.plugin)
            }
            _ if p.name.starts_with("_arg_") => "an unnamed value is not supported here".to_string(),
            _ => format!("unknown or unsupported parameter <{} name=\"{}\">", p.value.tag(), p.name),
        };
        let mut e = p.loc.err(format!("{}: {what}", self.what()));
        if !known.is_empty() && !p.name.starts_with("_arg_") {
            e = e.with_hint(did_you_mean(&p.name, &known));
        }
        Err(e)
    }
}
