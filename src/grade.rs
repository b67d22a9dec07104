//! Grading: a solution sheet's exercises against students' answer files.

pub mod compare;
