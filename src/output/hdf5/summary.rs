//! Any `serde::Serialize` value stored as HDF5 groups and attributes, the
//! way `gallop run` stores the summary `--json` prints under
//! `/transient/summary`:
//!
//! - the whole value as JSON text in the attribute `json`;
//! - an object as a group, a member of it by its key;
//! - a number, string or boolean as an attribute (integers as i64 or u64,
//!   other numbers as f64, strings as variable-length UTF-8, booleans as
//!   u8 0 / 1);
//! - an array of numbers (nulls as NaN, then f64), of strings or of booleans
//!   as one array attribute;
//! - any other array as a group whose members are named by their 0-based
//!   index, zero-padded to one width (`0` … `9`, `00` … `11`), so they list
//!   in order;
//! - `null` as nothing (absent), as is a NaN, which JSON writes as `null`.

use hdf5_pure::{AttrValue, Error, Group};
use serde_json::Value;

/// Stages `value` as the member `name` of `parent` (applied with the file's
/// next commit).
///
/// # Errors
///
/// hdf5-pure's error if a group or attribute cannot be staged (a name the
/// parent already has, say).
pub(super) fn stage(parent: &Group, name: &str, value: &Value) -> Result<(), Error> {
    let name = name.replace('/', "_");
    match value {
        Value::Null => Ok(()),
        Value::Object(members) => {
            let g = parent.create_group(&name)?;
            members.iter().try_for_each(|(k, v)| stage(&g, k, v))
        }
        Value::Array(items) => match scalar_array(items) {
            Some(attr) => parent.set_attr(&name, attr),
            None => {
                let g = parent.create_group(&name)?;
                let width = items.len().saturating_sub(1).to_string().len();
                items
                    .iter()
                    .enumerate()
                    .try_for_each(|(i, v)| stage(&g, &format!("{i:0width$}"), v))
            }
        },
        scalar => parent.set_attr(&name, scalar_attr(scalar)),
    }
}

/// A number, string or boolean as an attribute value.
fn scalar_attr(v: &Value) -> AttrValue {
    match v {
        Value::Bool(b) => AttrValue::U8(u8::from(*b)),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => AttrValue::I64(i),
            (None, Some(u)) => AttrValue::U64(u),
            _ => AttrValue::F64(n.as_f64().unwrap_or(f64::NAN)),
        },
        Value::String(s) => AttrValue::VarLenString(s.clone()),
        // Not reached: `stage` handles the other kinds.
        _ => AttrValue::VarLenString(v.to_string()),
    }
}

/// An array of scalars of one kind as one attribute; `None` for any other
/// array (and for an empty one, which has no kind: it becomes an empty group).
fn scalar_array(items: &[Value]) -> Option<AttrValue> {
    let numbers =
        items.iter().any(Value::is_number) && items.iter().all(|v| v.is_number() || v.is_null());
    if numbers {
        let ints: Option<Vec<i64>> = items.iter().map(Value::as_i64).collect();
        return Some(match ints {
            Some(ints) => AttrValue::I64Array(ints),
            None => AttrValue::F64Array(
                items
                    .iter()
                    .map(|v| v.as_f64().unwrap_or(f64::NAN))
                    .collect(),
            ),
        });
    }
    if !items.is_empty() && items.iter().all(Value::is_string) {
        let strings = items.iter().filter_map(Value::as_str).map(str::to_string);
        return Some(AttrValue::VarLenStringArray(strings.collect()));
    }
    if !items.is_empty() && items.iter().all(Value::is_boolean) {
        let flags = items.iter().filter_map(Value::as_bool).map(u8::from);
        return Some(AttrValue::U8Array(flags.collect()));
    }
    None
}
