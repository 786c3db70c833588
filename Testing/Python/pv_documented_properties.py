"""pvpython: the property names the documentation uses are the names paraview.simple has.

Reads the property tables of Documentation/user-guide.md (each marked with
`<!-- property table: <proxy> -->`) and every call of a plugin proxy with keyword arguments in
the README, the user guide and the help sections (Plugin/Help/*.html). For each table it checks
that the proxy's properties are exactly the rows, that the label column is the GUI label and the
default column the proxy's default; then every documented name is set through
paraview.simple.SetProperties to a value different from its default and read back. Information
properties (the smoother's Last* outputs) are documented with the default "(output)" and read.
"""
import html
import os
import re
import sys

from paraview import simple

simple.LoadPlugin(os.environ["HCS_PLUGIN"], remote=False)

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROXIES = (
    "HierarchicalCADSmoother",
    "GmshCADMeshReader",
    "MeshDistortionQuality",
    "CADDegreeElevation",
    "CheckedVTUReader",
)
failures = []


def check(condition, what):
    print(("ok: " if condition else "FAILED: ") + what)
    if not condition:
        failures.append(what)


def read(relative):
    with open(os.path.join(root, relative), encoding="utf-8") as f:
        return f.read()


def property_tables(text):
    """{proxy: [(name, label, default), ...]} from the marked Markdown tables."""
    tables = {}
    for match in re.finditer(r"<!-- property table: (\w+) -->\n((?:\|.*\n)+)", text):
        rows = []
        for line in match.group(2).splitlines()[2:]:  # skip the header and the rule
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            rows.append((cells[0].strip("`"), cells[1], cells[2]))
        tables[match.group(1)] = rows
    return tables


def documented_calls(text):
    """(proxy, keyword) for every `Proxy(..., Keyword=...)` in a code example."""
    calls = []
    for match in re.finditer(r"\b(%s)\(([^()]*)\)" % "|".join(PROXIES), text):
        for keyword in re.findall(r"\b(\w+)\s*=", match.group(2)):
            calls.append((match.group(1), keyword))
    return calls


def make(proxy_name):
    return getattr(simple, proxy_name)()


def default_as_text(proxy, name):
    """The default of a new proxy's property, written the way the tables write it."""
    prop = proxy.GetProperty(name)
    sm = prop.SMProperty
    if hasattr(prop, "GetArrayName"):  # an array selection: the XML default's array name
        return sm.GetDefaultValue(4)
    if isinstance(sm.GetElement(0), str):
        default = sm.GetDefaultValue(0)
    else:
        default = sm.GetElement(0)
    if sm.FindDomain("vtkSMBooleanDomain"):
        return "on" if default else "off"
    if isinstance(default, str):
        return default if default else "(empty)"
    return default


def same_default(documented, actual):
    if isinstance(actual, str):
        return documented == actual
    try:
        return float(documented) == float(actual)
    except ValueError:
        return False


def other_value(proxy, name):
    """(value to set through paraview.simple, the property elements it must give)."""
    prop = proxy.GetProperty(name)
    sm = prop.SMProperty
    if hasattr(prop, "GetArrayName"):
        return ["POINTS", "SomeOtherArray"], ["0", "SomeOtherArray"]
    value = sm.GetElement(0)
    if sm.FindDomain("vtkSMBooleanDomain"):
        return 1 - value, [1 - value]
    enumeration = sm.FindDomain("vtkSMEnumerationDomain")
    if enumeration:
        entry = next(i for i in range(enumeration.GetNumberOfEntries())
                     if enumeration.GetEntryValue(i) != value)
        return enumeration.GetEntryText(entry), [enumeration.GetEntryValue(entry)]
    if isinstance(value, str):
        path = os.path.join(root, "Data", "fig1_face.step")
        return path, [path]
    if isinstance(value, float):
        new = value * 0.5 if value else 0.25
        return new, [new]
    return value + 1, [value + 1]


def elements(proxy, name):
    sm = proxy.GetProperty(name).SMProperty
    if sm.GetNumberOfElements() == 5:  # array selection: association and name
        return [sm.GetElement(3), sm.GetElement(4)]
    return [sm.GetElement(i) for i in range(sm.GetNumberOfElements())]


tables = property_tables(read("Documentation/user-guide.md"))
check(sorted(tables) == sorted(PROXIES), "a property table for each proxy: %s" % sorted(tables))
for proxy_name, rows in sorted(tables.items()):
    proxy = make(proxy_name)
    names = [name for name, _, _ in rows]
    # Internal properties are the plugin's plumbing, not for users (see the XML).
    actual = sorted(name for name in set(proxy.ListProperties()) - {"Input"}
                    if not proxy.GetProperty(name).SMProperty.GetIsInternal())
    check(sorted(names) == actual, "%s: the table lists every property %s" % (proxy_name, actual))
    for name, label, default in rows:
        prop = proxy.GetProperty(name)
        if prop is None:
            check(False, "%s.%s exists" % (proxy_name, name))
            continue
        check(prop.SMProperty.GetXMLLabel() == label,
              "%s.%s: label '%s' (documented '%s')"
              % (proxy_name, name, prop.SMProperty.GetXMLLabel(), label))
        if prop.SMProperty.GetInformationOnly():
            # Read back from the filter, never set: documented as "(output)".
            check(default == "(output)", "%s.%s: an output, documented as such (%r)"
                  % (proxy_name, name, default))
            proxy.UpdatePropertyInformation()
            check(proxy.GetPropertyValue(name) is not None, "%s.%s can be read through "
                  "paraview.simple (%r)" % (proxy_name, name, proxy.GetPropertyValue(name)))
            continue
        actual_default = default_as_text(proxy, name)
        check(same_default(default, actual_default),
              "%s.%s: default %r (documented %r)" % (proxy_name, name, actual_default, default))
        value, expected = other_value(proxy, name)
        simple.SetProperties(proxy, **{name: value})
        check(elements(proxy, name) == expected,
              "%s.%s = %r through paraview.simple (gives %r)"
              % (proxy_name, name, value, elements(proxy, name)))
    simple.Delete(proxy)

sources = ["README.md", "Documentation/user-guide.md", "Documentation/data-and-reader.md"]
sources += [os.path.join("Plugin", "Help", f)
            for f in sorted(os.listdir(os.path.join(root, "Plugin", "Help")))]
calls = []
for source in sources:
    calls += [(source,) + call for call in documented_calls(html.unescape(read(source)))]
check(len(calls) >= 5, "the docs have examples with keyword arguments (%d found)" % len(calls))
for source, proxy_name, keyword in calls:
    if keyword == "Input":
        continue
    proxy = make(proxy_name)
    check(proxy.GetProperty(keyword) is not None,
          "%s: %s(%s=...) is a property" % (source, proxy_name, keyword))
    if proxy.GetProperty(keyword) is not None:
        simple.SetProperties(proxy, **{keyword: other_value(proxy, keyword)[0]})
    simple.Delete(proxy)

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
