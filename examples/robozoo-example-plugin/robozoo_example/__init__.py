"""An example robozoo plugin package: ``pip install examples/robozoo-example-plugin`` adds ``wobbler``."""
