#include "apm/server/api.hpp"

#include <chrono>

namespace apm::server {
namespace {

nlohmann::json errorSchema() {
  return {{"type", "object"},
          {"required", {"error"}},
          {"properties",
           {{"error",
             {{"type", "object"},
              {"required", {"code", "message"}},
              {"properties",
               {{"code", {{"type", "string"}}},
                {"message", {{"type", "string"}}},
                {"field", {{"type", "string"}}}}}}}}}};
}

nlohmann::json jsonResponse(const std::string& description, const std::string& schema_ref) {
  return {{"description", description},
          {"content", {{"application/json", {{"schema", {{"$ref", schema_ref}}}}}}}};
}

}  // namespace

nlohmann::json openApiDocument(const ApiInfo& info) {
  nlohmann::json paths;
  paths["/api/health"]["get"] = {
      {"summary", "Liveness: the server's version, commit and uptime"},
      {"responses", {{"200", jsonResponse("the server is up", "#/components/schemas/Health")}}}};
  paths["/api/openapi.json"]["get"] = {
      {"summary", "This document"},
      {"responses", {{"200", {{"description", "the OpenAPI 3 document"}}}}}};
  return {{"openapi", "3.0.3"},
          {"info",
           {{"title", "actpermoma planning server"},
            {"version", info.version},
            {"description", "Active perception for mobile manipulation (ActPerMoMa) over REST. "
                            "Errors are JSON: {\"error\": {\"code\", \"message\", \"field\"?}}."}}},
          {"paths", paths},
          {"components",
           {{"schemas",
             {{"Error", errorSchema()},
              {"Health",
               {{"type", "object"},
                {"required", {"status", "version", "commit", "uptime_s"}},
                {"properties",
                 {{"status", {{"type", "string"}, {"enum", {"ok"}}}},
                  {"version", {{"type", "string"}}},
                  {"commit", {{"type", "string"}}},
                  {"uptime_s", {{"type", "number"}}}}}}}}},
            {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

std::shared_ptr<Router> makeApiRouter(const ApiInfo& info) {
  auto router = std::make_shared<Router>();
  const auto started = std::chrono::steady_clock::now();
  router->add("GET", "/api/health", [info, started](const Request&) {
    const double uptime_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return Response{200, "application/json",
                    nlohmann::json{{"status", "ok"},
                                   {"version", info.version},
                                   {"commit", info.commit},
                                   {"uptime_s", uptime_s}}
                        .dump()};
  });
  const std::string document = openApiDocument(info).dump(1);
  router->add("GET", "/api/openapi.json", [document](const Request&) {
    return Response{200, "application/json", document};
  });
  return router;
}

}  // namespace apm::server
