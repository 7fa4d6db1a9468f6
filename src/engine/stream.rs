//! JSON-lines streaming (placeholder; see `marrt stream`).
