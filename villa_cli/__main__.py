from villa_cli.main import cli

cli(prog_name="villa")
