"""Gas dispersion per species: gas catalogue, filament model, concentration queries, mean field."""
