//! Structured mutations of JSON documents for fuzzing the JSON inputs
//! (exact geometry, vertex specs, parameter files): a valid document is
//! parsed into a tree and edited at nodes picked by pre-order number.
//!
//! Shared by the fuzz tests of several crates (`#[path]`-included).

#![allow(dead_code)]

use proptest::prelude::*;
use serde_json::{json, Value};

/// Values that steer a reader into its checks: counts at and beyond limits,
/// numbers that overflow or underflow, wrong types.
pub fn hostile_values() -> Vec<Value> {
    vec![
        json!(0),
        json!(1),
        json!(-1),
        json!(2),
        json!(3),
        json!(4),
        json!(32),
        json!(33),
        json!(64),
        json!(65),
        json!(255),
        json!(256),
        json!(4096),
        json!(4097),
        json!(1_000_000_000u64),
        json!(u32::MAX),
        json!(u32::MAX as u64 + 1),
        json!(u64::MAX),
        json!(i64::MIN),
        json!(0.5),
        json!(-0.5),
        json!(1e-300),
        json!(5e-324),
        json!(1e300),
        json!(-1e300),
        json!(f64::MAX),
        json!(true),
        json!(null),
        json!(""),
        json!("NaN"),
        json!("inf"),
        json!("u0"),
        json!("v9"),
        json!("G1"),
        json!("G2"),
        json!("two"),
        json!([]),
        json!([0]),
        json!([0, 0, 0]),
        json!([1e300, -1e300, 1e300]),
        json!([[0, 0], [1, 0], [0, 1]]),
        json!({}),
        json!({ "type": "plane" }),
    ]
}

/// One edit. `at` picks a node (pre-order, modulo the node count) or a
/// container (modulo the container count), `slot` an element of it.
#[derive(Clone, Debug)]
pub enum Edit {
    /// Replace the node with `hostile_values()[value]`.
    Replace { at: usize, value: usize },
    /// Multiply a number by a factor (0, -1, 1 + 1e-12, 1e-9, 1e9...).
    Scale { at: usize, factor: f64 },
    /// Remove an element of an array or a field of an object (wrong
    /// counts, missing fields).
    Remove { at: usize, slot: usize },
    /// Repeat an element of an array (duplicated indices, ids, points).
    Duplicate { at: usize, slot: usize },
    /// Wrap the node in `depth` arrays (deep nesting).
    Nest { at: usize, depth: usize },
    /// Put a copy of node `from` at node `at`.
    Copy { at: usize, from: usize },
}

pub fn edit() -> impl Strategy<Value = Edit> {
    let n = hostile_values().len();
    prop_oneof![
        4 => (any::<usize>(), 0..n).prop_map(|(at, value)| Edit::Replace { at, value }),
        5 => (any::<usize>(), prop::sample::select(vec![0.0, -1.0, 1.0 + 1e-12, 1e-9, 1e9, 0.5, 2.0]))
            .prop_map(|(at, factor)| Edit::Scale { at, factor }),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(at, slot)| Edit::Remove { at, slot }),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(at, slot)| Edit::Duplicate { at, slot }),
        1 => (any::<usize>(), prop::sample::select(vec![1usize, 8, 127, 128, 200, 1000]))
            .prop_map(|(at, depth)| Edit::Nest { at, depth }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(at, from)| Edit::Copy { at, from }),
    ]
}

/// Which nodes an edit may pick.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Any,
    Container,
    Number,
}

fn is(v: &Value, kind: Kind) -> bool {
    match kind {
        Kind::Any => true,
        Kind::Container => v.is_array() || v.is_object(),
        Kind::Number => v.is_number(),
    }
}

/// Nodes of `kind` in the tree.
fn count(v: &Value, kind: Kind) -> usize {
    let inner: usize = match v {
        Value::Array(a) => a.iter().map(|c| count(c, kind)).sum(),
        Value::Object(o) => o.values().map(|c| count(c, kind)).sum(),
        _ => 0,
    };
    usize::from(is(v, kind)) + inner
}

/// The `n`-th node of `kind` in pre-order.
fn nth<'a>(v: &'a mut Value, n: &mut usize, kind: Kind) -> Option<&'a mut Value> {
    if is(v, kind) {
        if *n == 0 {
            return Some(v);
        }
        *n -= 1;
    }
    let children: Vec<&'a mut Value> = match v {
        Value::Array(a) => a.iter_mut().collect(),
        Value::Object(o) => o.values_mut().collect(),
        _ => Vec::new(),
    };
    children.into_iter().find_map(|c| nth(c, n, kind))
}

/// Node number `at` (modulo their count) of `kind`, if there is any.
fn node_mut(v: &mut Value, at: usize, kind: Kind) -> Option<&mut Value> {
    let total = count(v, kind);
    if total == 0 {
        return None;
    }
    nth(v, &mut (at % total), kind)
}

/// Applies `e` to `doc` (edits that find nothing to act on do nothing).
pub fn apply(doc: &mut Value, e: &Edit) {
    match *e {
        Edit::Replace { at, value } => {
            if let Some(node) = node_mut(doc, at, Kind::Any) {
                *node = hostile_values()[value].clone();
            }
        }
        Edit::Scale { at, factor } => {
            if let Some(node) = node_mut(doc, at, Kind::Number) {
                let x = node.as_f64().expect("a number") * factor;
                *node = serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number);
            }
        }
        Edit::Remove { at, slot } => match node_mut(doc, at, Kind::Container) {
            Some(Value::Array(a)) if !a.is_empty() => {
                let i = slot % a.len();
                a.remove(i);
            }
            Some(Value::Object(o)) if !o.is_empty() => {
                let key = o.keys().nth(slot % o.len()).cloned().expect("in range");
                o.remove(&key);
            }
            _ => {}
        },
        Edit::Duplicate { at, slot } => {
            if let Some(Value::Array(a)) = node_mut(doc, at, Kind::Container) {
                if !a.is_empty() {
                    let i = slot % a.len();
                    let copy = a[i].clone();
                    a.insert(i, copy);
                }
            }
        }
        Edit::Nest { at, depth } => {
            if let Some(node) = node_mut(doc, at, Kind::Any) {
                let mut v = node.take();
                for _ in 0..depth {
                    v = Value::Array(vec![v]);
                }
                *node = v;
            }
        }
        Edit::Copy { at, from } => {
            let source = node_mut(doc, from, Kind::Any).map(|n| n.clone());
            if let (Some(source), Some(node)) = (source, node_mut(doc, at, Kind::Any)) {
                *node = source;
            }
        }
    }
}

/// JSON text of `v`. serde_json writes deep nesting without limit (its
/// recursion limit is on reading), so this never fails for our trees.
pub fn text(v: &Value) -> String {
    serde_json::to_string(v).expect("values serialise")
}

/// Byte-level damage to JSON text: cut it, or splice in a snippet.
#[derive(Clone, Debug)]
pub enum TextEdit {
    Truncate(usize),
    Insert(usize, usize),
}

pub const SNIPPETS: &[&str] = &[
    ",",
    "]",
    "}",
    "[",
    "{",
    "\"",
    ":",
    "-",
    "1e400",
    "NaN",
    "Infinity",
    "null",
    "\\u0000",
    "\"id\":\"x\",",
    "\"sides\":4096,",
    "\"depth\":32,",
    "\"edge\":1,",
];

pub fn text_edit() -> impl Strategy<Value = TextEdit> {
    prop_oneof![
        any::<usize>().prop_map(TextEdit::Truncate),
        (any::<usize>(), 0..SNIPPETS.len()).prop_map(|(at, s)| TextEdit::Insert(at, s)),
    ]
}

pub fn apply_text(text: &mut String, e: &TextEdit) {
    // Cut and splice at character boundaries only (the input is a &str).
    let boundary = |text: &String, i: usize| {
        let mut i = i % (text.len() + 1);
        while !text.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    match *e {
        TextEdit::Truncate(at) => {
            let i = boundary(text, at);
            text.truncate(i);
        }
        TextEdit::Insert(at, s) => {
            let i = boundary(text, at);
            text.insert_str(i, SNIPPETS[s]);
        }
    }
}
