#!/usr/bin/python3
"""The validator of the API's traffic (validate_api_log.py) fails where it must: a deliberately
wrong answer, an undocumented status or path, a broken document. Run by ctest with the document."""
import copy
import io
import json
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stdout

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import validate_api_log as v  # noqa: E402

DOCUMENT = os.environ.get("PLANS_OPENAPI", os.path.join(os.path.dirname(__file__), "..", "..", "api", "openapi.json"))

POSITION = {"time": "2026-01-02T03:04:05.678Z", "lat_deg": 65.0, "lon_deg": 25.0, "height_m": 123.5,
            "heading_deg": 90.0, "speed_mps": 10.0, "speed_kmh": 36.0, "vn_mps": 0.25, "ve_mps": 9.75,
            "sigma": {"north_m": 12.0, "east_m": 13.0, "height_m": 14.0, "heading_deg": 0.5},
            "utm": {"zone": 35, "hemisphere": "N", "easting_m": 500000.0, "northing_m": 7209000.0},
            "mgrs": "35WMQ0000009000", "gyro_mode": "gyrocompass", "status": "ok", "last_fix_age_s": None}


def exchange(method, path, status, body, content_type="application/json"):
    return {"method": method, "path": path, "status": status, "content_type": content_type,
            "body": body if isinstance(body, str) else json.dumps(body)}


class Validator(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(DOCUMENT, encoding="utf-8") as f:
            cls.doc = json.load(f)
        cls.document = v.Document(cls.doc)

    def problems(self, ex):
        return v.check_exchange(self.document, ex)

    def test_a_right_answer_passes(self):
        self.assertEqual(self.problems(exchange("GET", "/api/v1/position", 200, POSITION)), [])
        self.assertEqual(self.problems(exchange("GET", "/api/v1/track?limit=2", 200, {"points": [], "count": 0})), [])
        self.assertEqual(self.problems(exchange("GET", "/api/v1/position", 503, {"error": "no solution yet"})), [])

    def test_a_wrong_body_fails_naming_the_request_and_the_key(self):
        wrong = dict(POSITION, lat_deg="65.0")
        p = self.problems(exchange("GET", "/api/v1/position?x=1", 200, wrong))
        self.assertEqual(len(p), 1, p)
        self.assertIn("GET /api/v1/position?x=1 -> 200", p[0])
        self.assertIn("/lat_deg", p[0])
        missing = dict(POSITION)
        del missing["status"]
        self.assertTrue(self.problems(exchange("GET", "/api/v1/position", 200, missing)))
        extra = dict(POSITION, surprise=1)
        self.assertTrue(self.problems(exchange("GET", "/api/v1/position", 200, extra)))

    def test_an_error_that_is_not_the_error_document_fails(self):
        self.assertTrue(self.problems(exchange("GET", "/api/v1/track?limit=0", 400, {"message": "limit"})))
        self.assertTrue(self.problems(exchange("GET", "/api/v1/nothing", 404, "not found", "text/plain")))

    def test_an_undocumented_status_or_content_type_fails(self):
        p = self.problems(exchange("GET", "/api/v1/health", 418, {"error": "teapot"}))
        self.assertTrue(p and "418 is not documented" in p[0], p)
        p = self.problems(exchange("GET", "/api/v1/track.gpx", 200, "<gpx/>", "text/xml"))
        self.assertTrue(p and "content type" in p[0], p)
        self.assertTrue(self.problems(exchange("GET", "/api/v1/track", 200, "not json")))

    def test_a_path_not_in_the_document_fails_unless_it_is_a_404(self):
        p = self.problems(exchange("GET", "/api/v1/secret", 200, {}))
        self.assertTrue(p and "not in the document" in p[0], p)
        self.assertEqual(self.problems(exchange("GET", "/api/v1/tracks", 404, {"error": "no such endpoint"})), [])
        self.assertEqual(self.problems(exchange("POST", "/api/v1/track", 405, {"error": "method POST"})), [])
        p = self.problems(exchange("POST", "/api/v1/track", 200, {"error": "x"}))
        self.assertTrue(p and "POST is not documented" in p[0], p)

    def test_path_templates_and_head(self):
        self.assertEqual(self.document.match("/api/v1/waypoints/17"), "/api/v1/waypoints/{id}")
        self.assertIsNone(self.document.match("/api/v1/waypoints/17/x"))
        self.assertEqual(self.problems(exchange("HEAD", "/api/v1/position", 200, "")), [])

    def test_geojson_is_checked_against_its_schema(self):
        good = {"type": "FeatureCollection", "features": [
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [25.0, 65.0, 100.0]},
             "properties": {"time": "2026-01-02T03:04:05.678Z", "heading_deg": 1.0, "speed_mps": 2.0,
                            "sigma_north_m": 3.0, "sigma_east_m": None}}]}
        self.assertEqual(self.problems(exchange("GET", "/api/v1/track.geojson", 200, good, "application/geo+json")), [])
        bad = copy.deepcopy(good)
        bad["features"][0]["geometry"]["coordinates"] = [25.0]
        self.assertTrue(self.problems(exchange("GET", "/api/v1/track.geojson", 200, bad, "application/geo+json")))

    def test_the_document_is_openapi_3_1_and_a_broken_one_fails(self):
        self.assertEqual(v.check_document(self.doc), [])
        broken = copy.deepcopy(self.doc)
        broken["openapi"] = "3.0.3"
        del broken["paths"]["/api/v1/position"]["get"]["responses"]
        broken["paths"]["/api/v1/state"]["get"]["responses"]["200"]["content"]["application/json"]["schema"] = {
            "$ref": "#/components/schemas/Nothing"}
        broken["components"]["schemas"]["Bad"] = {"type": "integer", "minimum": "zero"}
        p = v.check_document(broken)
        text = "\n".join(p)
        self.assertIn("not 3.1.x", text)
        self.assertIn("GET /api/v1/position: no responses", text)
        self.assertIn("Nothing", text)
        self.assertIn("components.schemas.Bad", text)

    def test_the_program_exits_1_and_prints_the_request(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "system_test_x.jsonl"), "w", encoding="utf-8") as f:
                f.write(json.dumps(exchange("GET", "/api/v1/position", 200, POSITION)) + "\n")
                f.write(json.dumps(exchange("GET", "/api/v1/state", 200, {"time": None})) + "\n")
            out = io.StringIO()
            with redirect_stdout(out):
                status = v.main(["--document", DOCUMENT, d])
            self.assertEqual(status, 1, out.getvalue())
            self.assertIn("system_test_x.jsonl:2: GET /api/v1/state -> 200", out.getvalue())
            self.assertIn("2 answers checked", out.getvalue())


if __name__ == "__main__":
    unittest.main()
