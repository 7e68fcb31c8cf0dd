"""Result tables as gran-analyze writes them, held as numpy arrays."""

import types


class Table:
    """One result table of gran-analyze (the layout of its .h5/.csv result files).

    table["G"] or table.columns["G"] is a read-only float64 array (one value per row);
    table.units["G"] and table.descriptions["G"] give the column's unit (gran's reduced
    units: sigma, m, v0) and meaning; table.attributes holds the table's scalars (source
    file, N, box, frames used, ...). list(table) gives the column names.
    """

    def __init__(self, data):
        self.name = data["name"]
        self.columns = types.MappingProxyType(dict(data["columns"]))
        self.units = types.MappingProxyType(dict(data["units"]))
        self.descriptions = types.MappingProxyType(dict(data["descriptions"]))
        self.attributes = types.MappingProxyType(dict(data["attributes"]))

    def __getitem__(self, column):
        return self.columns[column]

    def __iter__(self):
        return iter(self.columns)

    def __len__(self):
        return len(self.columns)

    def __repr__(self):
        return f"<gran.Table {self.name!r}: {', '.join(self.columns)}>"
