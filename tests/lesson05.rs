//! Lesson 05
