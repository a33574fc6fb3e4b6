from hom.cli import entry

entry()
