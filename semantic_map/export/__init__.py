"""The map in other tools' formats: a networkx graph (GraphML, node-link JSON), a Spark-DSG scene graph
(Hydra's JSON) and a live or recorded Rerun view.

```python
from semantic_map.export import to_networkx, to_spark_dsg, write_graph
g = smap.to_networkx()                    # or to_networkx(map_document)
write_graph(smap, "map.graphml")          # format from the extension (.graphml, .json, .dsg.json)
```
networkx ships with the core install; spark-dsg is the ``graph`` extra, rerun-sdk the ``live`` extra.
"""

from __future__ import annotations

from ..errors import MissingExtraError
from .graph import building_node, group_node, object_node, place_node, to_networkx
from .spark import GROUPS_LAYER, to_spark_dsg
from .tabletop import interpretation_to_networkx
from .writers import GraphFormat, graph_format_of, write_graph

__all__ = [
    "GROUPS_LAYER",
    "GraphFormat",
    "MissingExtraError",
    "building_node",
    "graph_format_of",
    "group_node",
    "interpretation_to_networkx",
    "object_node",
    "place_node",
    "to_networkx",
    "to_spark_dsg",
    "write_graph",
]
