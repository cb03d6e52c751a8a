//! Evaluation: from the AST to a [`crate::drawing::Drawing`].
