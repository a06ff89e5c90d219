"""xacro input: the sandboxed child process (`expansion`) and its side (`sandbox`, `guard`,
`messages`, `dom`, `failures`)."""
