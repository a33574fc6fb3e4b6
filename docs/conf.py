"""Sphinx configuration of hom's documentation: MyST Markdown pages, the notebooks rendered from
their stored outputs (myst-nb, never executed here), autodoc for the public API, the PyData theme.

    python -m sphinx -W -b html docs docs/_build/html
"""

import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

project = "hom"
author = "the hom developers"
copyright = "2026, the hom developers"
release = "0.1.0"

extensions = ["myst_nb", "sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinx.ext.viewcode"]
myst_enable_extensions = ["dollarmath", "colon_fence"]
nb_execution_mode = "off"  # the notebooks' stored outputs are shown as they are
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
html_theme = "pydata_sphinx_theme"
html_title = "hom"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2, "header_links_before_dropdown": 4,
                      "navbar_align": "left"}
# every page is a top-level page (the toctrees are on the index), so the left column would be
# empty everywhere: the article takes its width instead
html_sidebars = {"**": []}
html_css_files = ["hom.css"]
html_js_files = ["hom.js"]
autodoc_typehints = "none"
autodoc_member_order = "bysource"
napoleon_google_docstring = True
napoleon_numpy_docstring = False
suppress_warnings = ["myst.header"]
nitpicky = False

# The notebooks live in notebooks/ (beside the code that runs them); the site shows their .ipynb
# twins with the outputs stored there, copied in at build time.
_NB = Path(__file__).parent / "notebooks"
_NB.mkdir(exist_ok=True)
for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
    shutil.copy2(nb, _NB / nb.name)
# The figures the pages show come from data/figures (made by tools/make_figures.py).
_FIG = Path(__file__).parent / "_static" / "figures"
_FIG.mkdir(parents=True, exist_ok=True)
for png in sorted((ROOT / "data" / "figures").glob("*.png")):
    shutil.copy2(png, _FIG / png.name)
(_FIG / "animations").mkdir(exist_ok=True)
for gif in sorted((ROOT / "data" / "figures" / "animations").glob("*.gif")):
    shutil.copy2(gif, _FIG / "animations" / gif.name)
# The config reference is generated from the schema, so it cannot disagree with the code.
from hom.schema import schema_markdown  # noqa: E402

(Path(__file__).parent / "user-guide" / "_schema.md").write_text(schema_markdown() + "\n")
html_static_path = ["_static"]
