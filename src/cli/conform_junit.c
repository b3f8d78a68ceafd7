/* conform_junit.c - frictris conform's JUnit XML file: one <testsuite>
 * per stage, one <testcase> per vector and per random scene, the report
 * of a divergence in its <failure>, scenes not run <skipped/>.  This is
 * the subset of the format that GitLab, Jenkins and GitHub Actions read
 * (the Ant JUnit task's schema). */
#include "conform.h"
#include "util.h"

#include <string.h>

/* text as XML character data or attribute value: the five entities, and
 * bytes XML 1.0 cannot hold, or that are not ASCII (a report quotes the
 * other implementation's bytes as they are), as '?'. */
static void xml_text(const char *text, FILE *out)
{
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
        if (*p == '\n' || *p == '\t') { /* kept in text, and as themselves in attributes */
            fprintf(out, "&#%d;", *p);
            continue;
        }
        switch (*p) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        case '\'': fputs("&apos;", out); break;
        default: fputc(*p >= 0x20 && *p < 0x7f ? *p : '?', out);
        }
    }
}

static const char *class_message(conform_class c)
{
    switch (c) {
    case CONFORM_FORMAT: return "format only: every value agrees, the spelling differs";
    case CONFORM_VALUES: return "the model departs from the spec";
    case CONFORM_MISSING: return "an output was not written or cannot be read";
    case CONFORM_FAILED: return "the command failed";
    case CONFORM_TIMEOUT: return "the command did not end in time";
    default: return "";
    }
}

/* One suite: the cases of cf whose suite is name. */
static void suite(const conform *cf, const char *name, FILE *out)
{
    size_t tests = 0, failures = 0, skipped = 0;
    double seconds = 0;
    for (size_t i = 0; i < cf->n_cases; i++)
        if (strcmp(cf->cases[i].suite, name) == 0) {
            tests++;
            failures += cf->cases[i].cls != CONFORM_PASS && cf->cases[i].cls != CONFORM_SKIPPED;
            skipped += cf->cases[i].cls == CONFORM_SKIPPED;
            seconds += cf->cases[i].seconds;
        }
    fprintf(out,
            "  <testsuite name=\"conform.%s\" tests=\"%zu\" failures=\"%zu\" errors=\"0\" "
            "skipped=\"%zu\" time=\"%.3f\">\n",
            name, tests, failures, skipped, seconds);
    for (size_t i = 0; i < cf->n_cases; i++) {
        const conform_case *c = &cf->cases[i];
        if (strcmp(c->suite, name) != 0)
            continue;
        fprintf(out, "    <testcase classname=\"conform.%s\" name=\"", name);
        xml_text(c->name, out);
        fprintf(out, "\" time=\"%.3f\"", c->seconds);
        if (c->cls == CONFORM_PASS) {
            fputs("/>\n", out);
            continue;
        }
        if (c->cls == CONFORM_SKIPPED) {
            fputs(">\n      <skipped message=\"not run: the random stage stopped at its first "
                  "divergence\"/>\n    </testcase>\n",
                  out);
            continue;
        }
        fprintf(out, ">\n      <failure message=\"%s (%s)\" type=\"%s\">", class_message(c->cls),
                ft_area_name(c->area), c->cls == CONFORM_VALUES ? ft_area_name(c->area) : "run");
        xml_text(c->report != NULL ? c->report : "", out);
        fputs("</failure>\n    </testcase>\n", out);
    }
    fputs("  </testsuite>\n", out);
}

int conform_junit_write(const conform *cf, const char *path)
{
    cli_output o;
    int st = cli_output_open(&o, path, "--junit");
    if (st != 0)
        return st;
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"frictris conform\">\n",
          o.f);
    suite(cf, "vectors", o.f);
    suite(cf, "random", o.f);
    fputs("</testsuites>\n", o.f);
    return cli_output_close(&o, true);
}
