//! Formula expressions: parsing, exact symbolic derivatives, compiled evaluation.
