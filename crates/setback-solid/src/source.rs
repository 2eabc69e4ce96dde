//! Where a soup's vertices and polygons are in the file it was read from
//! ([`SourceMap`]), and errors said in the file's own terms
//! ([`SourceMap::locate`], [`SourceMap::places_of_round_error`]).
//!
//! Soup indices count from 0 in reading order. Files count their own way:
//! OBJ vertices and faces from 1, OFF from 0, STL facets from 1 (an STL
//! "vertex" is a distinct corner, counted from 1 in order of appearance).
//! Text formats also give the line each element is written on (from 1).
//! The map is a value beside the soup, made by the readers
//! ([`crate::read::read_path_mapped`]); a [`SolidError`] keeps soup indices and
//! is turned into file terms structurally, through the elements it names
//! ([`SolidError::elements`]). Tests: `numbered_messages` below and
//! `tests/source_lines.rs`.

use crate::{Format, RoundError, Solid, SolidError};
use std::fmt;

/// A vertex or polygon an error names, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Element {
    /// A vertex.
    Vertex(u32),
    /// A polygon (a face of OBJ or OFF, a facet of STL).
    Polygon(u32),
}

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Element::Vertex(v) => write!(f, "vertex {v}"),
            Element::Polygon(p) => write!(f, "polygon {p}"),
        }
    }
}

/// An element of the file (numbered as the file counts) and the line it is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ElementLine {
    /// The element, in the file's numbering.
    pub element: Element,
    /// Its line, from 1.
    pub line: usize,
}

/// A soup's elements in the file they were read from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceMap {
    /// The file's format: it says how the file counts.
    pub format: Format,
    /// Per soup vertex, the line it is written on (text formats; empty for
    /// binary STL).
    pub vertex_lines: Vec<usize>,
    /// Per soup polygon, the line it is written on (for ASCII STL the
    /// facet's `facet` line; empty for binary STL).
    pub polygon_lines: Vec<usize>,
}

/// A [`SolidError`] in the file's terms: numbered as the file counts, with
/// the lines of the elements it names.
#[derive(Clone, Debug, PartialEq)]
pub struct LocatedError {
    /// The error, its vertex and polygon numbers counted as the file counts.
    pub error: SolidError,
    /// The lines of the elements it names, in the order it names them.
    pub lines: Vec<ElementLine>,
    /// The file's format.
    pub format: Format,
}

impl fmt::Display for LocatedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.error)?;
        write_lines(f, &self.lines)?;
        write!(f, "; {}", self.format.numbering())
    }
}

impl std::error::Error for LocatedError {}

/// `" (polygon 4 is on line 12, vertex 7 on line 3)"`, or nothing.
pub fn write_lines(f: &mut impl fmt::Write, lines: &[ElementLine]) -> fmt::Result {
    for (k, l) in lines.iter().enumerate() {
        let (open, verb) = if k == 0 { (" (", " is") } else { (", ", "") };
        write!(f, "{open}{}{verb} on line {}", l.element, l.line)?;
    }
    if !lines.is_empty() {
        write!(f, ")")?;
    }
    Ok(())
}

impl Format {
    /// The first vertex number and the first polygon number of the format.
    pub fn first_numbers(self) -> (u32, u32) {
        match self {
            Format::Obj | Format::Stl => (1, 1),
            Format::Off => (0, 0),
        }
    }

    /// How the format counts, for messages.
    pub fn numbering(self) -> &'static str {
        match self {
            Format::Obj => "OBJ numbers: vertices and faces from 1",
            Format::Off => "OFF numbers: vertices and faces from 0",
            Format::Stl => "STL numbers: polygons are facets from 1, vertices the distinct corners from 1 in order of appearance",
        }
    }
}

impl SourceMap {
    /// A map without lines (binary files, or soups made in code).
    pub fn without_lines(format: Format) -> SourceMap {
        SourceMap {
            format,
            vertex_lines: Vec::new(),
            polygon_lines: Vec::new(),
        }
    }

    /// Soup element `e` as the file counts it.
    pub fn numbered(&self, e: Element) -> Element {
        let (v, p) = self.format.first_numbers();
        match e {
            Element::Vertex(i) => Element::Vertex(i + v),
            Element::Polygon(i) => Element::Polygon(i + p),
        }
    }

    /// The line soup element `e` is on, if known.
    pub fn line(&self, e: Element) -> Option<usize> {
        match e {
            Element::Vertex(i) => self.vertex_lines.get(i as usize).copied(),
            Element::Polygon(i) => self.polygon_lines.get(i as usize).copied(),
        }
    }

    /// Soup element `e` in words, as the file numbers it and with its line
    /// where known: `"the file's vertex 7 (line 3)"`.
    pub fn describe(&self, e: Element) -> String {
        file_words(self.numbered(e), self.line(e))
    }

    /// The file's element and its line for soup element `e`.
    fn element_line(&self, e: Element) -> Option<ElementLine> {
        Some(ElementLine {
            element: self.numbered(e),
            line: self.line(e)?,
        })
    }

    /// `e` in the file's terms.
    pub fn locate(&self, e: SolidError) -> LocatedError {
        let mut lines: Vec<ElementLine> = Vec::new();
        for element in e.elements() {
            if let Some(l) = self.element_line(element) {
                if !lines.contains(&l) {
                    lines.push(l);
                }
            }
        }
        let (v, p) = self.format.first_numbers();
        LocatedError {
            error: e.numbered_from(v, p),
            lines,
            format: self.format,
        }
    }

    /// Where the solid vertices and faces a rounding error names are in the
    /// file: for a vertex the file's vertex, for a face the first polygon
    /// it was merged from, each with its line; `(solid element, file
    /// element)` pairs, in the order the error names them (for a vertex
    /// that cannot be blended, the vertex, then the faces its message
    /// names).
    pub fn places_of_round_error(
        &self,
        solid: &Solid,
        e: &RoundError,
    ) -> Vec<(SolidElement, Element, Option<usize>)> {
        let mut places = Vec::new();
        let mut named = e.solid_elements();
        if let RoundError::Vertex { vertex, source, .. } = e {
            // The faces the blend's message names, numbered in the star.
            let ring = &solid.ring(*vertex).faces;
            let faces = crate::round::options::blend_error_faces(source).into_iter();
            named.extend(
                faces
                    .filter_map(|k| ring.get(k))
                    .map(|&f| SolidElement::Face(f)),
            );
        }
        for s in named {
            let soup = match s {
                SolidElement::Vertex(v) => Element::Vertex(solid.source_vertex(v)),
                SolidElement::Face(f) => {
                    Element::Polygon(solid.faces()[f as usize].source_polygons[0])
                }
            };
            let place = (s, self.numbered(soup), self.line(soup));
            if !places.contains(&place) {
                places.push(place);
            }
        }
        places
    }

    /// [`SourceMap::places_of_round_error`] as words: `"; face 3 is the
    /// file's polygon 5 (line 12), vertex 2 the file's vertex 7 (line 3)
    /// (OBJ numbers: ...)"`, or nothing when the error names no vertex or
    /// face.
    pub fn describe_round_error(&self, solid: &Solid, e: &RoundError) -> String {
        let places = self.places_of_round_error(solid, e);
        let parts: Vec<String> = places
            .iter()
            .enumerate()
            .map(|(k, (s, f, line))| {
                let verb = if k == 0 { " is" } else { "" };
                format!("{s}{verb} {}", file_words(*f, *line))
            })
            .collect();
        if parts.is_empty() {
            return String::new();
        }
        format!("; {} ({})", parts.join(", "), self.format.numbering())
    }
}

/// `"the file's vertex 7 (line 3)"`, or without the line.
fn file_words(element: Element, line: Option<usize>) -> String {
    match line {
        Some(l) => format!("the file's {element} (line {l})"),
        None => format!("the file's {element}"),
    }
}

/// A vertex or face of a [`Solid`], as a rounding error names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolidElement {
    /// A solid vertex.
    Vertex(u32),
    /// A solid face.
    Face(u32),
}

impl fmt::Display for SolidElement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolidElement::Vertex(v) => write!(f, "vertex {v}"),
            SolidElement::Face(p) => write!(f, "face {p}"),
        }
    }
}

impl RoundError {
    /// The solid vertices and faces the error names, in order (edges are
    /// named by their vertices where the message gives them).
    pub fn solid_elements(&self) -> Vec<SolidElement> {
        use RoundError as E;
        use SolidElement::{Face, Vertex};
        match self {
            E::Vertex { vertex, .. } | E::SetbackTooSmall { vertex, .. } => vec![Vertex(*vertex)],
            E::SetbackTooLarge { vertices, .. } | E::RadiusTooLargeForEdge { vertices, .. } => {
                vertices.iter().map(|&v| Vertex(v)).collect()
            }
            E::FaceTooSmall { face, .. } => vec![Face(*face)],
            E::SpringCurveLeavesFace { vertex, face } => vec![Vertex(*vertex), Face(*face)],
            E::Options(_)
            | E::Params(_)
            | E::SharpEdgesUnsupported { .. }
            | E::TessellatedSurface { .. } => Vec::new(),
        }
    }
}

impl SolidError {
    /// The soup vertices and polygons the error names, in the order its
    /// message names them.
    pub fn elements(&self) -> Vec<Element> {
        use crate::ModelChange as C;
        use Element::{Polygon, Vertex};
        use SolidError as E;
        match self {
            E::Empty | E::SizeOutOfRange { .. } => Vec::new(),
            E::IndexOutOfRange { polygon, .. }
            | E::TooFewVertices { polygon, .. }
            | E::ZeroAreaPolygon { polygon, .. }
            | E::FlatShell { polygon, .. }
            | E::InvalidMergedFace { polygon, .. } => vec![Polygon(*polygon)],
            E::NonFiniteVertex { vertex, .. }
            | E::NonManifoldVertex { vertex, .. }
            | E::HealingMovesTooFar { vertex, .. } => vec![Vertex(*vertex)],
            E::ZeroLengthEdge { polygon, a, b, .. } => {
                vec![Polygon(*polygon), Vertex(*a), Vertex(*b)]
            }
            E::RepeatedVertex {
                polygon,
                first,
                second,
            } => vec![Polygon(*polygon), Vertex(*first), Vertex(*second)],
            E::NonPlanarPolygon {
                polygon, vertex, ..
            } => vec![Polygon(*polygon), Vertex(*vertex)],
            E::SelfIntersectingPolygon { polygon, edges } => {
                let mut v = vec![Polygon(*polygon)];
                v.extend(edges.iter().flatten().map(|&x| Vertex(x)));
                v
            }
            E::OpenSurface { a, b, polygon } => vec![Vertex(*a), Vertex(*b), Polygon(*polygon)],
            E::NonManifoldEdge { a, b, polygons } => {
                let mut v = vec![Vertex(*a), Vertex(*b)];
                v.extend(polygons.iter().map(|&p| Polygon(p)));
                v
            }
            E::InconsistentOrientation { a, b, polygons } => vec![
                Polygon(polygons[0]),
                Polygon(polygons[1]),
                Vertex(*a),
                Vertex(*b),
            ],
            E::HealingChangesModel { vertex, change } => {
                let other = match change {
                    C::FaceTurnsOver { polygon } | C::DoesNotSettle { polygon, .. } => {
                        Polygon(*polygon)
                    }
                    C::EdgeCollapses { other, .. } => Vertex(*other),
                };
                vec![Vertex(*vertex), other]
            }
        }
    }
}
