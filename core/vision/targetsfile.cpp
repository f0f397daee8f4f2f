// SPDX-License-Identifier: BSD-3-Clause
#include "targetsfile.h"

#include "jsonfile.h"

#include "core/format.h"

#include <cmath>

namespace coil::vision {

namespace {

constexpr const char *kSchema = "coilpilot.targets/1";
// A plate fits in a metre; a larger coordinate is a unit mistake (µm, px).
constexpr double kMaxCoordinateMm = 1000.0;

Result<TargetPlan> fromJson(const json::Value &root)
{
    if (!root.isObject())
        return Error{format("expected an object {\"schema\": \"{}\", \"targetsMm\": [...]}, found {}",
                            kSchema, json::typeName(root.type()))};
    if (Status known = json::rejectUnknownMembers(root, {"schema", "targetsMm", "anchorsPerTarget"}); !known)
        return Error{known.error()};

    const json::Value *schema = root.find("schema");
    if (!schema)
        return Error{format("schema: missing (expected \"{}\")", kSchema)};
    if (!schema->isString() || schema->string() != kSchema)
        return Error{format("schema: expected \"{}\", found {}", kSchema,
                            schema->isString() ? quote(schema->string()) : json::typeName(schema->type()))};

    const json::Value *targets = root.find("targetsMm");
    if (!targets)
        return Error{"targetsMm: missing (expected [[x, y], ...] in mm)"};
    if (!targets->isArray())
        return Error{format("targetsMm: expected an array of [x, y] pairs, found {}", json::typeName(targets->type()))};
    if (targets->array().empty())
        return Error{"targetsMm: the list is empty; at least one target is needed"};

    TargetPlan plan;
    for (std::size_t i = 0; i < targets->array().size(); ++i) {
        const json::Value &pair = targets->array()[i];
        if (!pair.isArray() || pair.array().size() != 2)
            return Error{format("targetsMm[{}]: expected [x, y] (two numbers, mm), found {}", i,
                                pair.isArray() ? format("an array of {}", pair.array().size())
                                               : std::string(json::typeName(pair.type())))};
        double xy[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
            const json::Value &v = pair.array()[k];
            if (!v.isNumber())
                return Error{format("targetsMm[{}][{}]: expected a number, found {}", i, k, json::typeName(v.type()))};
            if (std::abs(v.number()) > kMaxCoordinateMm)
                return Error{format("targetsMm[{}][{}]: {} mm is beyond {} mm from the marker", i, k,
                                    v.number(), kMaxCoordinateMm)};
            xy[k] = v.number();
        }
        plan.targetsMm.emplace_back(xy[0], xy[1]);
    }

    if (const json::Value *perTarget = root.find("anchorsPerTarget")) {
        if (!perTarget->isNumber() || perTarget->number() < 1 || perTarget->number() > 1000
            || perTarget->number() != std::floor(perTarget->number()))
            return Error{"anchorsPerTarget: expected an integer from 1 to 1000"};
        plan.anchorsPerTarget = static_cast<int>(perTarget->number());
    }
    return plan;
}

} // namespace

Result<TargetPlan> parseTargetsJson(std::string_view text)
{
    const auto root = json::parse(text);
    if (!root)
        return Error{root.error()};
    return fromJson(root.value());
}

Result<TargetPlan> readTargetsFile(const std::string &path)
{
    const auto root = readJsonFile(path);
    if (!root)
        return Error{root.error()};
    auto plan = fromJson(root.value());
    if (!plan)
        return Error{format("{}: {}", path, plan.error())};
    return plan;
}

} // namespace coil::vision
