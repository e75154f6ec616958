# expect: 1:1: error: the graph has no nodes
description: a graph file with nothing in it
