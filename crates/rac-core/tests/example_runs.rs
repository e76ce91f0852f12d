//! The custom-regularizer example runs to the end (its own asserts check Theorem 5).

#[path = "../../../examples/custom_regularizer.rs"]
mod example;

#[test]
fn custom_regularizer_example_runs() {
    example::main().expect("the example succeeds");
}
