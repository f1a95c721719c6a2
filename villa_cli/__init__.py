"""villa command line: click commands that parse, call the engine and format output."""
