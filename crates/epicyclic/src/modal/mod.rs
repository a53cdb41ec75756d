//! Modal analysis (being written).
