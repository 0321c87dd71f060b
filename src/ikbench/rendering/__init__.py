"""How a table, a figure and a sentence are written, for every page the workflow makes: the
table model and its CSV/HTML/LaTeX output, the one number format, the figure style and its
legibility check, the markup shared by HTML and LaTeX, pdflatex, and the Jinja templates
(``templates/``)."""
