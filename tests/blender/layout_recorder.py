"""A stand-in for ``bpy.types.UILayout`` that records what a panel asks it to draw.

Every property and operator is checked against Blender's RNA as it is drawn (a
missing one raises, where Blender would draw an error), lists are filled by
calling the UIList's own ``draw_item``, and each item's enabled and alert state
is worked out at the end from the layouts around it, as Blender does.
"""

import types

import bpy

__all__ = ["Layout", "draw_panel"]


class Item:
    def __init__(self, layout, kind, text, icon="NONE", **kw):
        self.layout, self.kind, self.text, self.icon = layout, kind, text, icon
        self.__dict__.update(kw)

    @property
    def enabled(self):
        return all(lay.enabled and lay.active for lay in self.layout.chain())

    @property
    def alert(self):
        return any(lay.alert for lay in self.layout.chain())

    def __repr__(self):
        return f"<{self.kind} {self.text!r}{'' if self.enabled else ' disabled'}{' alert' if self.alert else ''}>"


class OperatorProps:
    """What ``layout.operator()`` returns: setting an unknown property fails, as in Blender."""

    def __init__(self, rna):
        object.__setattr__(self, "_rna", rna)
        object.__setattr__(self, "values", {})

    def __setattr__(self, name, value):
        if name not in self._rna.properties:
            raise AttributeError(f"operator {self._rna.identifier} has no property {name!r}")
        self.values[name] = value


class Layout:
    def __init__(self, context, parent=None, kind="layout"):
        self.context, self.parent, self.kind = context, parent, kind
        self.items = parent.items if parent is not None else []
        self.enabled = self.active = True
        self.alert = False
        self.scale_x = self.scale_y = 1.0
        self.use_property_split = self.use_property_decorate = False

    def chain(self):
        lay = self
        while lay is not None:
            yield lay
            lay = lay.parent

    # sub-layouts
    def _sub(self, kind):
        return Layout(self.context, self, kind)

    def row(self, align=False, heading=""):
        return self._sub("row")

    def column(self, align=False, heading=""):
        return self._sub("column")

    def box(self):
        return self._sub("box")

    def split(self, factor=0.0, align=False):
        return self._sub("split")

    def grid_flow(self, row_major=False, columns=0, even_columns=False, even_rows=False, align=False):
        return self._sub("grid")

    # items
    def separator(self, factor=1.0):
        self.items.append(Item(self, "separator", ""))

    def label(self, text="", icon="NONE", **kw):
        self.items.append(Item(self, "label", text, icon))

    def prop(self, data, property, text=None, icon="NONE", **kw):
        rna = data.bl_rna.properties.get(property)
        if rna is None:
            raise AttributeError(f"{data.bl_rna.identifier} has no property {property!r}")
        self.items.append(Item(self, "prop", rna.name if text is None else text, icon,
                               data=data, prop=property, value=getattr(data, property)))

    def operator(self, idname, text=None, icon="NONE", **kw):
        module, name = idname.split(".")
        rna = getattr(getattr(bpy.ops, module), name).get_rna_type()     # KeyError if not registered
        props = OperatorProps(rna)
        self.items.append(Item(self, "operator", rna.name if text is None else text, icon,
                               idname=idname, props=props))
        return props

    def template_list(self, listtype_name, list_id, dataptr, propname, active_dataptr, active_propname,
                      rows=5, **kw):
        cls = getattr(bpy.types, listtype_name)                          # must be registered
        sub = self._sub("list")
        self.items.append(Item(sub, "list", listtype_name))
        for index, item in enumerate(getattr(dataptr, propname)):
            row = sub._sub("list_item")
            cls.draw_item(None, self.context, row, dataptr, item, 0, active_dataptr, active_propname, index)

    # what the user reads
    def of(self, kind):
        return [i for i in self.items if i.kind == kind]

    def labels(self):
        return [i.text for i in self.of("label")]

    def operators(self):
        """idname -> the items drawn for it (one operator may be drawn twice)."""
        out = {}
        for i in self.of("operator"):
            out.setdefault(i.idname, []).append(i)
        return out

    def props(self):
        return {i.prop: i for i in self.of("prop")}


def draw_panel(panel_cls, obj):
    """Run ``panel_cls.draw`` with ``obj`` active; return the recording layout."""
    with bpy.context.temp_override(active_object=obj, object=obj):
        layout = Layout(bpy.context)
        panel_cls.draw(types.SimpleNamespace(layout=layout), bpy.context)
    return layout
