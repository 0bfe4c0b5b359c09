//! Formatting item by item: the source text grows one item at a time, so the syntax tree of
//! only one item is alive at once (a whole large model as one tree took gigabytes).
//!
//! `prettyplease` prints a file as its inner attributes followed by each item in turn, with
//! nothing between them, so formatting the items one by one and concatenating the texts is
//! the same text as formatting them as one file.

use crate::error::CodegenError;
use proc_macro2::TokenStream;
use quote::quote;
use syn::{Item, Stmt};

/// Formatted source text, appended to item by item.
#[derive(Default)]
pub(super) struct Formatter {
    text: String,
}

/// A `syn` error as the emitter's error.
pub(super) fn syntax(e: syn::Error) -> CodegenError {
    CodegenError::Syntax(e.to_string())
}

impl Formatter {
    /// A formatter whose text starts with `header`.
    pub(super) fn new(header: String) -> Formatter {
        Formatter { text: header }
    }

    /// Append items (and, first in a crate root, inner attributes) given as tokens.
    pub(super) fn tokens(&mut self, tokens: TokenStream) -> Result<(), CodegenError> {
        let file: syn::File = syn::parse2(tokens).map_err(syntax)?;
        self.text.push_str(&prettyplease::unparse(&file));
        Ok(())
    }

    /// Append one item.
    pub(super) fn item(&mut self, item: Item) {
        let file = syn::File {
            shebang: None,
            frontmatter: None,
            attrs: Vec::new(),
            items: vec![item],
        };
        self.text.push_str(&prettyplease::unparse(&file));
    }

    /// Append text formatted elsewhere (by another formatter).
    pub(super) fn text(&mut self, text: &str) {
        self.text.push_str(text);
    }

    /// The text so far.
    pub(super) fn finish(self) -> String {
        self.text
    }
}

/// A function item from its attributes and signature as tokens (`#[doc] fn f(…) -> T`) and
/// its body as statements.
pub(super) fn function(head: TokenStream, body: Vec<Stmt>) -> Result<Item, CodegenError> {
    let mut f: syn::ItemFn = syn::parse2(quote!(#head {})).map_err(syntax)?;
    f.block.stmts = body;
    Ok(Item::Fn(f))
}
