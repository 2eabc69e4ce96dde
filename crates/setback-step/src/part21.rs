//! The text layer of ISO 10303-21 (a "Part 21" exchange file): numbered
//! entity instances, REAL and STRING literals, the header and the trailer.
//! Output only: a list of instances, each written once, in order.

use glam::DVec3;
use std::fmt::Write;

/// An entity instance name, `#k`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Id(pub usize);

impl std::fmt::Display for Id {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "#{}", self.0)
    }
}

/// The DATA section under construction.
#[derive(Debug, Default)]
pub struct Part21 {
    data: String,
    next: usize,
}

impl Part21 {
    /// An empty DATA section.
    pub fn new() -> Self {
        Part21 {
            data: String::new(),
            next: 1,
        }
    }

    /// Adds the instance `#k=TEXT;` (`text` is a simple `NAME(...)` or a
    /// complex `(A(...)B(...))` record) and returns `#k`.
    pub fn add(&mut self, text: &str) -> Id {
        let id = Id(self.next);
        self.next += 1;
        let _ = writeln!(self.data, "{id}={text};");
        id
    }

    /// Number of instances written.
    pub fn len(&self) -> usize {
        self.next - 1
    }

    /// Whether no instance was written.
    pub fn is_empty(&self) -> bool {
        self.next == 1
    }

    /// The whole exchange file: header (`name`, the `description` lines,
    /// the AP214 schema), data, trailer.
    pub fn finish(&self, name: &str, description: &[String]) -> String {
        let mut out = String::with_capacity(self.data.len() + 512);
        out.push_str("ISO-10303-21;\nHEADER;\n");
        let description = list(description.iter().map(|d| string(d)));
        let _ = writeln!(out, "FILE_DESCRIPTION({description},'2;1');");
        let _ = writeln!(
            out,
            "FILE_NAME({},'',(''),(''),'setback','setback','');",
            string(name)
        );
        out.push_str("FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\n");
        out.push_str("ENDSEC;\nDATA;\n");
        out.push_str(&self.data);
        out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
        out
    }
}

/// A REAL literal: the shortest decimal that reads back as `x`, with the
/// decimal point Part 21 requires (`1.`, `1.5E-07`). `x` must be finite.
pub fn real(x: f64) -> String {
    debug_assert!(x.is_finite());
    let s = format!("{x:?}");
    match s.split_once('e') {
        Some((mantissa, exponent)) => {
            let dot = if mantissa.contains('.') { "" } else { "." };
            format!("{mantissa}{dot}E{exponent}")
        }
        None if s.contains('.') => s,
        None => format!("{s}."),
    }
}

/// A list of REALs, `(a,b,c)`.
pub fn reals(xs: impl IntoIterator<Item = f64>) -> String {
    list(xs.into_iter().map(real))
}

/// The three coordinates of `p`, `(x,y,z)`.
pub fn triple(p: DVec3) -> String {
    reals(p.to_array())
}

/// A STRING literal: apostrophes doubled, other characters outside
/// printable ASCII replaced (names only, so nothing is lost that matters).
pub fn string(s: &str) -> String {
    let body: String = s
        .chars()
        .map(|c| if (' '..='~').contains(&c) { c } else { '_' })
        .collect::<String>()
        .replace('\'', "''")
        .replace('\\', "_");
    format!("'{body}'")
}

/// An aggregate `(a,b,...)` of already formatted items.
pub fn list<S: AsRef<str>>(items: impl IntoIterator<Item = S>) -> String {
    let mut out = String::from("(");
    for (k, item) in items.into_iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str(item.as_ref());
    }
    out.push(')');
    out
}

/// A list of instance names, `(#1,#2)`.
pub fn ids(items: &[Id]) -> String {
    list(items.iter().map(Id::to_string))
}

/// A BOOLEAN/LOGICAL literal.
pub fn boolean(b: bool) -> &'static str {
    if b {
        ".T."
    } else {
        ".F."
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_have_a_decimal_point_and_round_trip() {
        for (x, text) in [
            (1.0, "1.0"),
            (-0.5, "-0.5"),
            (1e-7, "1.E-7"),
            (1.5e20, "1.5E20"),
            (0.0, "0.0"),
        ] {
            assert_eq!(real(x), text);
        }
        for x in [std::f64::consts::PI, -1.0 / 3.0, 6.02e23, 1e-300] {
            let t = real(x);
            assert!(t.contains('.'), "{t}");
            assert_eq!(t.parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn instances_are_numbered_in_order() {
        let mut p = Part21::new();
        assert!(p.is_empty());
        let a = p.add("CARTESIAN_POINT('',(0.,0.,0.))");
        let b = p.add(&format!("VERTEX_POINT('',{a})"));
        assert_eq!((a, b, p.len()), (Id(1), Id(2), 2));
        let text = p.finish("it's", &["one".into(), "two".into()]);
        assert!(text.contains("FILE_DESCRIPTION(('one','two'),'2;1');"));
        assert!(text.starts_with("ISO-10303-21;\nHEADER;"));
        assert!(text.contains("FILE_NAME('it''s'"));
        assert!(text.contains("#2=VERTEX_POINT('',#1);\n"));
        assert!(text.ends_with("END-ISO-10303-21;\n"));
        assert_eq!(ids(&[a, b]), "(#1,#2)");
        assert_eq!(string("a\u{e9}"), "'a_'");
    }
}
