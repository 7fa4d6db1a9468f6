//! Python values to the library's inputs: cells `(x, y)`, lists of them, plans, and the
//! 2-D obstacle array of a grid, from lists, tuples or numpy arrays alike; and library errors
//! to `ValueError`.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A library error as the `ValueError` Python raises for bad input: the library's message.
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The items of `obj` (any iterable: a list, a tuple, a numpy array's rows), or a
/// `ValueError` saying that `what` must be a sequence of `of`.
fn items<'py>(obj: &Bound<'py, PyAny>, what: &str, of: &str) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(PyValueError::new_err(format!(
            "{what}: must be a sequence of {of}, got a string"
        )));
    }
    let iter = obj.try_iter().map_err(|_| {
        let kind = obj
            .get_type()
            .name()
            .map_or_else(|_| "?".to_owned(), |n| n.to_string());
        PyValueError::new_err(format!("{what}: must be a sequence of {of}, got {kind}"))
    })?;
    iter.collect()
}

/// One cell `(x, y)`: two whole numbers.
pub fn cell(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[i64; 2]> {
    let xy = items(obj, what, "two whole numbers (x, y)")?;
    let [x, y] = xy.as_slice() else {
        return Err(PyValueError::new_err(format!(
            "{what}: a cell is (x, y), got {} numbers",
            xy.len()
        )));
    };
    let whole = |v: &Bound<'_, PyAny>| {
        v.extract::<i64>().map_err(|_| {
            PyValueError::new_err(format!("{what}: coordinates must be whole numbers"))
        })
    };
    Ok([whole(x)?, whole(y)?])
}

/// A list of cells, `what[i]` naming each in errors.
pub fn cells(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[i64; 2]>> {
    items(obj, what, "cells (x, y)")?
        .iter()
        .enumerate()
        .map(|(i, c)| cell(c, &format!("{what}[{i}]")))
        .collect()
}

/// A plan: per agent, its cells at t = 0, 1, … (lists, or an agents × steps × 2 array).
pub fn paths_of(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<[i64; 2]>>> {
    items(obj, "paths", "paths, one per agent")?
        .iter()
        .enumerate()
        .map(|(i, p)| cells(p, &format!("paths[{i}]")))
        .collect()
}

/// The obstacle array of a grid, indexed `[y, x]`, as Moving AI rows (`@` blocked, `.`
/// free) for the library's map reader, which checks them (no rows, empty rows, ragged rows,
/// too large a side). A numpy array is read whole, by numpy; anything else row by row, each
/// value by its truth.
pub fn obstacle_rows(obj: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    let row = |blocked: &mut dyn Iterator<Item = bool>| -> String {
        blocked.map(|b| if b { '@' } else { '.' }).collect()
    };
    if obj.hasattr("__array_interface__")? {
        let numpy = obj.py().import("numpy")?;
        let array = numpy.call_method1("asarray", (obj, "bool"))?;
        let shape: Vec<usize> = array.getattr("shape")?.extract()?;
        let &[height, width] = shape.as_slice() else {
            return Err(PyValueError::new_err(format!(
                "obstacles: must be a 2-D array indexed [y, x], got shape {shape:?}"
            )));
        };
        // `tobytes` writes C order (row after row) whatever the array's own layout.
        let bytes: Vec<u8> = array.call_method0("tobytes")?.extract()?;
        if width == 0 {
            return Ok(vec![String::new(); height]);
        }
        return Ok(bytes
            .chunks(width)
            .map(|r| row(&mut r.iter().map(|&b| b != 0)))
            .collect());
    }
    let rows: Vec<String> = items(obj, "obstacles", "rows")?
        .iter()
        .enumerate()
        .map(|(y, r)| {
            let what = format!("obstacles[{y}]");
            let values = items(r, &what, "values (true: blocked)")?;
            let blocked: Vec<bool> = values
                .iter()
                .map(|v| v.is_truthy())
                .collect::<PyResult<_>>()?;
            Ok(row(&mut blocked.into_iter()))
        })
        .collect::<PyResult<_>>()?;
    // Named here as the caller wrote them; the map reader would call them `map[y]`.
    if let Some(first) = rows.first()
        && let Some(y) = rows.iter().position(|r| r.len() != first.len())
    {
        return Err(PyValueError::new_err(format!(
            "obstacles[{y}]: {} values, but obstacles[0] has {}: the rows must be of one length",
            rows[y].len(),
            first.len()
        )));
    }
    Ok(rows)
}
