"""One module per command turning user values into a `Result`; `robot.Robot` is the facade."""
