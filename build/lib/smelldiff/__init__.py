"""SmellDiffusion: language-grounded navigation to named gas leaks."""

__version__ = "0.1.0"
